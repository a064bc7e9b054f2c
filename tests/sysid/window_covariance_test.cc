// The covariance accumulated from lagged products equals the one of explicitly
// stacked windows, and the model equals least squares on explicit CVA states.
#include "sysid/window_covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

TEST(WindowCovariance, EqualsExplicitWindowsAndSkipsEpisodeBoundaries) {
  const Model truth = random_system(3, 1, 2, 7);
  Dataset data = simulate(truth, 3, 60, 8);
  data.episodes[1].u.conservativeResize(45, Eigen::NoChange);  // uneven episode lengths
  data.episodes[1].y.conservativeResize(45, Eigen::NoChange);
  data.episodes[2].u.conservativeResize(5, Eigen::NoChange);  // too short for one window
  data.episodes[2].y.conservativeResize(5, Eigen::NoChange);
  const int L = 3;
  const auto s = internal::channel_scaling(data);
  const auto wc = internal::window_covariance(data, s, L);

  const int d = 3;
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(2 * L * d, 2 * L * d);
  long windows = 0;
  for (const auto& e : data.episodes) {
    for (long t = L; t + L <= e.y.rows(); ++t) {
      Eigen::VectorXd z(2 * L * d);
      for (int a = 0; a < 2 * L; ++a) {
        z(a * d) = (e.u(t - L + a, 0) - s.mean(0)) / s.scale(0);
        for (int c = 0; c < 2; ++c)
          z(a * d + 1 + c) = (e.y(t - L + a, c) - s.mean(1 + c)) / s.scale(1 + c);
      }
      sum += z * z.transpose();
      ++windows;
    }
  }
  EXPECT_EQ(wc.windows, windows);
  EXPECT_EQ(windows, (60 - 2 * L + 1) + (45 - 2 * L + 1));
  EXPECT_LT((wc.S - sum / static_cast<double>(windows)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(WindowCovariance, ModelEqualsLeastSquaresOnExplicitStates) {
  const Model truth = random_system(2, 2, 2, 21);
  const Dataset data = simulate(truth, 2, 1500, 22);
  IdentifyOptions opt;
  opt.min_lag = opt.max_lag = 3;
  opt.max_order = 2;
  const Model model = identify(data, opt).model;
  ASSERT_EQ(model.n, 2);
  // Rows of Z = [x(t); u(t) - u_mean] and Y = [x(t+1); y(t) - y_mean] for every window.
  const int n = 2, m = 2, q = 2, l = 3;
  std::vector<Eigen::VectorXd> zs, ys;
  for (const auto& e : data.episodes) {
    for (long t = l; t + l <= e.y.rows(); ++t) {
      Eigen::VectorXd z(n + m), y(n + q);
      z << window_state(model, e.u, e.y, t), e.u.row(t).transpose() - model.u_mean;
      y << window_state(model, e.u, e.y, t + 1), e.y.row(t).transpose() - model.y_mean;
      zs.push_back(z);
      ys.push_back(y);
    }
  }
  Eigen::MatrixXd Z(n + m, static_cast<long>(zs.size())), Y(n + q, static_cast<long>(ys.size()));
  for (std::size_t i = 0; i < zs.size(); ++i)
    Z.col(static_cast<long>(i)) = zs[i], Y.col(static_cast<long>(i)) = ys[i];
  const Eigen::MatrixXd theta = (Z * Z.transpose()).ldlt().solve(Z * Y.transpose()).transpose();
  const Eigen::MatrixXd resid = Y - theta * Z;
  const Eigen::MatrixXd cov = resid * resid.transpose() / static_cast<double>(zs.size());
  const double tol = 1e-6;
  EXPECT_LT((theta.topLeftCorner(n, n) - model.A).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((theta.topRightCorner(n, m) - model.B).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((theta.bottomLeftCorner(q, n) - model.C).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((theta.bottomRightCorner(q, m) - model.D).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((cov.bottomRightCorner(q, q) - model.R).cwiseAbs().maxCoeff(), tol);
  const Eigen::MatrixXd K =
      cov.bottomRightCorner(q, q).ldlt().solve(cov.bottomLeftCorner(q, n)).transpose();
  EXPECT_LT((K - model.K).cwiseAbs().maxCoeff(), 1e-5);
}

}  // namespace
}  // namespace cvarl::sysid
