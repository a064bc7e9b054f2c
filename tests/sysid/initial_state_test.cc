// The free run's least-squares initial state, and the fit percentages of
// evaluate(), against hand computations and a simulated system with a known
// initial state.
#include "cvarl/sysid/initial_state.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cvarl/core/error.h"
#include "cvarl/core/random.h"
#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

// An episode of `system` from state x0 with white inputs of unit variance
// and white output noise of standard deviation `noise` on every output:
// y(t) = C x(t) + D du(t) + y_mean + noise * w(t), x(t+1) = A x + B du.
Sequence episode_from(const Model& system, const Eigen::VectorXd& x0, long rows, double noise,
                      std::uint64_t seed) {
  Rng rng(seed);
  auto normal = [&] { return normal_pair(rng).a; };
  Sequence s{Eigen::MatrixXd(rows, system.m), Eigen::MatrixXd(rows, system.q)};
  Eigen::VectorXd x = x0;
  for (long t = 0; t < rows; ++t) {
    Eigen::VectorXd du(system.m), w(system.q);
    for (int i = 0; i < system.m; ++i) du(i) = normal();
    for (int j = 0; j < system.q; ++j) w(j) = noise * normal();
    s.u.row(t) = (system.u_mean + du).transpose();
    s.y.row(t) = (system.C * x + system.D * du + system.y_mean + w).transpose();
    x = system.A * x + system.B * du;
  }
  return s;
}

Dataset one_episode(const Model& model, Sequence s) {
  Dataset d;  // evaluate() reads only the number of names
  d.input_names.assign(static_cast<std::size_t>(model.m), "u");
  d.output_names.assign(static_cast<std::size_t>(model.q), "y");
  d.episodes.push_back(std::move(s));
  return d;
}

// 100 (1 - |y - y_hat| / |y - mean y|) of one output column.
double fit_of(const Eigen::VectorXd& y, const Eigen::VectorXd& y_hat) {
  return 100.0 * (1.0 - (y - y_hat).norm() / (y.array() - y.mean()).matrix().norm());
}

Model scalar_model(double a, double d, const Eigen::MatrixXd& state_map) {
  Model m;
  m.l = 1;
  m.n = static_cast<int>(state_map.rows());
  m.m = m.q = 1;
  m.A = Eigen::MatrixXd::Constant(m.n, m.n, a);
  m.B = Eigen::MatrixXd::Zero(m.n, 1);
  m.C = Eigen::MatrixXd::Ones(1, m.n);
  m.D = Eigen::MatrixXd::Constant(1, 1, d);
  m.K = Eigen::MatrixXd::Zero(m.n, 1);
  m.R = Eigen::MatrixXd::Identity(1, 1);
  m.u_mean = m.y_mean = Eigen::VectorXd::Zero(1);
  m.state_map = state_map;
  m.input_names = {"u1"};
  m.output_names = {"y1"};
  return m;
}

TEST(FitPercent, EqualsAHandComputationOfAStaticModel) {
  // n = 0, y_hat = u: free run on t = 0..3, y - y_hat = (0, 0, 1, 0),
  // y - mean y = (-1.75, -0.75, 1.25, 1.25), |.|^2 = 6.75; one-step on
  // t = 1..3 (l = 1), mean 7/3, |y - mean y|^2 = 24/9.
  const Model m = scalar_model(0.0, 1.0, Eigen::MatrixXd::Zero(0, 2));
  Sequence s{Eigen::MatrixXd(4, 1), Eigen::MatrixXd(4, 1)};
  s.u << 0, 1, 2, 3;
  s.y << 0, 1, 3, 3;
  const PredictionErrors e = evaluate(m, one_episode(m, s));
  EXPECT_EQ(e.samples, 3);
  EXPECT_EQ(e.free_run_samples, 4);
  EXPECT_NEAR(e.free_run_fit[0], 100.0 * (1.0 - 1.0 / std::sqrt(6.75)), 1e-12);
  EXPECT_NEAR(e.one_step_fit[0], 100.0 * (1.0 - 1.0 / std::sqrt(24.0 / 9.0)), 1e-12);
  EXPECT_NEAR(e.free_run_mse[0], 0.25, 1e-15);
  EXPECT_NEAR(e.one_step_mse[0], 1.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(e.free_run_fit_mean, e.free_run_fit[0]);
}

TEST(FitPercent, EqualsAHandComputationOfAFirstOrderModel) {
  // x(t+1) = x(t) / 2, y = x, on y = (4, 2.5, 0.5, 0.75). Free run:
  // x0 = sum 2^-t y(t) / sum 4^-t = (175/32) / (85/64) = 70/17. One-step:
  // the window state x(1) = y(0) / 2 = 2, then 1 and 0.5: errors 0.5,
  // -0.5, 0.25 against y - mean y = 1.25, -0.75, -0.5 on t = 1..3.
  const Model m = scalar_model(0.5, 0.0, Eigen::MatrixXd{{0.0, 0.5}});
  Sequence s{Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd(4, 1)};
  s.y << 4, 2.5, 0.5, 0.75;
  const Eigen::VectorXd x0 = initial_state(m, s.u, s.y);
  ASSERT_EQ(x0.size(), 1);
  EXPECT_NEAR(x0(0), 70.0 / 17.0, 1e-13);
  const Eigen::VectorXd y_hat = (70.0 / 17.0) * Eigen::Vector4d(1, 0.5, 0.25, 0.125);
  const PredictionErrors e = evaluate(m, one_episode(m, s));
  EXPECT_NEAR(e.free_run_fit[0], fit_of(s.y.col(0), y_hat), 1e-12);
  EXPECT_NEAR(e.one_step_fit[0], 100.0 * (1.0 - 0.75 / std::sqrt(2.375)), 1e-12);
}

TEST(FitPercent, IsNaNForAConstantOutput) {
  const Model m = scalar_model(0.0, 1.0, Eigen::MatrixXd::Zero(0, 2));
  Sequence s{Eigen::MatrixXd(3, 1), Eigen::MatrixXd::Constant(3, 1, 2.0)};
  s.u << 0, 1, 2;
  const PredictionErrors e = evaluate(m, one_episode(m, s));
  EXPECT_TRUE(std::isnan(e.free_run_fit[0]));
  EXPECT_TRUE(std::isnan(e.one_step_fit_mean));
  EXPECT_NEAR(e.free_run_mse[0], 5.0 / 3.0, 1e-15);  // (2^2 + 1 + 0) / 3
}

TEST(InitialState, RecoversTheTrueStateWithinTheNoise) {
  // Output noise w ~ N(0, s^2 I) makes the least-squares error
  // x_hat - x0 ~ N(0, s^2 (G)^-1), G = sum_t (C A^t)^T C A^t, so
  // (x_hat - x0)^T G (x_hat - x0) / s^2 is chi-squared with n degrees of
  // freedom: below 18.5 (the 0.9995 quantile for n = 4) unless x_hat is wrong.
  RandomSystemOptions opt;
  opt.min_modulus = 0.85;
  opt.max_modulus = 0.97;
  const Model system = random_system(4, 2, 3, 81, opt);
  const Eigen::VectorXd x0 = Eigen::Vector4d(6, -4, 3, 5);
  const double noise = 0.2;
  const Sequence s = episode_from(system, x0, 400, noise, 82);
  const Eigen::VectorXd x_hat = initial_state(system, s.u, s.y);
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(4, 4), observed = system.C;
  for (long t = 0; t < 400; ++t) {
    gram += observed.transpose() * observed;
    observed = observed * system.A;
  }
  const Eigen::VectorXd err = x_hat - x0;
  const double chi2 = err.dot(gram * err) / (noise * noise);
  EXPECT_LT(chi2, 18.5) << "x_hat " << x_hat.transpose();
  EXPECT_LT(err.norm(), 0.1 * x0.norm());
}

TEST(InitialState, FreeRunFromItBeatsTheZeroAndTheWindowStart) {
  // A model identified on stationary data, judged on an episode that starts
  // far from rest. From t = 0, the least-squares start fits the transient
  // that a start from zero (the mean) misses. From t = l, the least-squares
  // state x(l) of rows l .. T-1 leaves a smaller free-run error than the CVA
  // window estimate from the first l samples (which need not hold if the
  // regression or its solution were wrong).
  RandomSystemOptions opt;
  opt.min_modulus = 0.85;
  opt.max_modulus = 0.95;
  const Model system = random_system(3, 1, 2, 94, opt);
  const Model model = identify(simulate(system, 3, 3000, 92), IdentifyOptions{}).model;
  ASSERT_EQ(model.n, 3);
  const Sequence s = episode_from(system, Eigen::Vector3d(8, -6, 7), 300, 0.2, 93);
  const Eigen::Index l = model.l, T = 300;

  const PredictionErrors e = evaluate(model, one_episode(model, s));
  const Eigen::MatrixXd from_fit = free_run(model, s.u, initial_state(model, s.u, s.y));
  const Eigen::MatrixXd from_zero = free_run(model, s.u, Eigen::VectorXd::Zero(model.n));
  double zero_fit = 0;
  for (int j = 0; j < 2; ++j) {
    const auto k = static_cast<std::size_t>(j);
    EXPECT_NEAR(e.free_run_fit[k], fit_of(s.y.col(j), from_fit.col(j)), 1e-9);
    zero_fit += fit_of(s.y.col(j), from_zero.col(j)) / 2;
  }
  EXPECT_EQ(e.free_run_samples, T);
  EXPECT_GT(e.free_run_fit_mean, zero_fit + 20.0);

  const Eigen::MatrixXd u_late = s.u.bottomRows(T - l), y_late = s.y.bottomRows(T - l);
  const Eigen::VectorXd x_window = window_state(model, s.u, s.y, l);
  const Eigen::VectorXd x_fit = initial_state(model, u_late, y_late);
  const double window_error = (y_late - free_run(model, u_late, x_window)).squaredNorm();
  const double fit_error = (y_late - free_run(model, u_late, x_fit)).squaredNorm();
  EXPECT_LT(fit_error, 0.95 * window_error);
  // No nearby start does better: the residual is orthogonal to the regression.
  for (int i = 0; i < model.n; ++i) {
    const Eigen::VectorXd nudged = x_fit + 1e-3 * Eigen::VectorXd::Unit(model.n, i);
    EXPECT_GT((y_late - free_run(model, u_late, nudged)).squaredNorm(), fit_error);
  }
}

TEST(InitialState, AnUnobservedDirectionGetsTheMinimumNormSolution) {
  // C sees only the first state of a diagonal A: the second entry of x0 is
  // not determined by the outputs and comes out 0.
  Model m = scalar_model(0.5, 0.0, Eigen::MatrixXd::Zero(2, 2));
  m.A = Eigen::Vector2d(0.5, 0.8).asDiagonal();
  m.C = Eigen::RowVector2d(1, 0);
  Sequence s{Eigen::MatrixXd::Zero(6, 1), Eigen::MatrixXd(6, 1)};
  s.y << 3, 1.5, 0.75, 0.375, 0.1875, 0.09375;
  const Eigen::VectorXd x0 = initial_state(m, s.u, s.y);
  EXPECT_NEAR(x0(0), 3.0, 1e-12);
  EXPECT_NEAR(x0(1), 0.0, 1e-12);
}

TEST(InitialState, LongEpisodesOfAStableModelGiveTheSameStateAsShortOnes) {
  // The regression is reduced block by block (256 steps each); a stable
  // model's later rows C A^t are tiny, so 2000 noiseless steps and the first
  // 100 give the same x0.
  const Model system = random_system(3, 1, 2, 95);
  const Sequence s = episode_from(system, Eigen::Vector3d(1, 2, -1), 2000, 0.0, 96);
  const Eigen::VectorXd all = initial_state(system, s.u, s.y);
  const Eigen::VectorXd head = initial_state(system, s.u.topRows(100), s.y.topRows(100));
  EXPECT_LT((all - Eigen::Vector3d(1, 2, -1)).norm(), 1e-9);
  EXPECT_LT((head - all).norm(), 1e-9);
}

TEST(InitialState, WrongSizesAreErrors) {
  const Model system = random_system(2, 1, 2, 97);
  EXPECT_THROW(initial_state(system, Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(5, 2)),
               InputError);
  EXPECT_THROW(initial_state(system, Eigen::MatrixXd::Zero(5, 1), Eigen::MatrixXd::Zero(4, 2)),
               InputError);
  EXPECT_THROW(free_run(system, Eigen::MatrixXd::Zero(5, 1), Eigen::VectorXd::Zero(3)),
               InputError);
}

}  // namespace
}  // namespace cvarl::sysid
