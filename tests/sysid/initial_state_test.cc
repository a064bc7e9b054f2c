// The least-squares initial state of the free run and of the one-step
// predictor, and the fit percentages of evaluate(), against hand
// computations and a simulated system with a known initial state.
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

Model scalar_model(double a, double k, double d, const Eigen::MatrixXd& state_map) {
  Model m;
  m.l = 1;
  m.n = static_cast<int>(state_map.rows());
  m.m = m.q = 1;
  m.A = Eigen::MatrixXd::Constant(m.n, m.n, a);
  m.B = Eigen::MatrixXd::Zero(m.n, 1);
  m.C = Eigen::MatrixXd::Ones(1, m.n);
  m.D = Eigen::MatrixXd::Constant(1, 1, d);
  m.K = Eigen::MatrixXd::Constant(m.n, 1, k);
  m.R = Eigen::MatrixXd::Identity(1, 1);
  m.u_mean = m.y_mean = Eigen::VectorXd::Zero(1);
  m.state_map = state_map;
  m.input_names = {"u1"};
  m.output_names = {"y1"};
  return m;
}

TEST(FitPercent, EqualsAHandComputationOfAStaticModel) {
  // n = 0, y_hat = u for both predictions, on t = 0..3: y - y_hat =
  // (0, 0, 1, 0), y - mean y = (-1.75, -0.75, 1.25, 1.25), |.|^2 = 6.75.
  const Model m = scalar_model(0.0, 0.0, 1.0, Eigen::MatrixXd::Zero(0, 2));
  Sequence s{Eigen::MatrixXd(4, 1), Eigen::MatrixXd(4, 1)};
  s.u << 0, 1, 2, 3;
  s.y << 0, 1, 3, 3;
  const PredictionErrors e = evaluate(m, one_episode(m, s));
  EXPECT_EQ(e.samples, 4);
  EXPECT_NEAR(e.free_run_fit[0], 100.0 * (1.0 - 1.0 / std::sqrt(6.75)), 1e-12);
  EXPECT_NEAR(e.one_step_fit[0], 100.0 * (1.0 - 1.0 / std::sqrt(6.75)), 1e-12);
  EXPECT_NEAR(e.free_run_mse[0], 0.25, 1e-15);
  EXPECT_NEAR(e.one_step_mse[0], 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(e.free_run_fit_mean, e.free_run_fit[0]);
}

TEST(FitPercent, EqualsAHandComputationOfAFirstOrderModel) {
  // x(t+1) = x(t) / 2 + e(t) / 4, y = x + e, on y = (4, 2.5, 0.5, 0.75).
  // Free run: x0 = sum 2^-t y(t) / sum 4^-t = (175/32) / (85/64) = 70/17.
  // One-step: the predictor x(t+1) = x(t) / 4 + y(t) / 4 gives
  // y_hat(t) = 4^-t x0 + z(t), z = (0, 1, 7/8, 11/32), so x0 = sum 4^-t
  // (y - z)(t) / sum 16^-t = (4 + 3/8 - 3/128 + 13/2048) / (4369/4096).
  const Model m = scalar_model(0.5, 0.25, 0.0, Eigen::MatrixXd::Zero(1, 2));
  Sequence s{Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd(4, 1)};
  s.y << 4, 2.5, 0.5, 0.75;
  EXPECT_NEAR(initial_state(m, s.u, s.y)(0), 70.0 / 17.0, 1e-13);
  const Eigen::Vector4d free_hat = (70.0 / 17.0) * Eigen::Vector4d(1, 0.5, 0.25, 0.125);
  const double x0 = (4 + 3.0 / 8 - 3.0 / 128 + 13.0 / 2048) / (4369.0 / 4096);
  const Eigen::Vector4d one_hat =
      x0 * Eigen::Vector4d(1, 0.25, 0.0625, 0.015625) + Eigen::Vector4d(0, 1, 0.875, 0.34375);
  const PredictionErrors e = evaluate(m, one_episode(m, s));
  EXPECT_NEAR(e.free_run_fit[0], fit_of(s.y.col(0), free_hat), 1e-12);
  EXPECT_NEAR(e.one_step_fit[0], fit_of(s.y.col(0), one_hat), 1e-12);
  EXPECT_NEAR(e.one_step_mse[0], (s.y.col(0) - one_hat).squaredNorm() / 4, 1e-14);
}

TEST(OneStepPredictor, IsTheEstimatorsRecursionFromTheFittedStart) {
  // The predictor model's free run on [u y] equals the innovation-form
  // recursion x(t+1) = A x + B du + K (y - y_mean - C x - D du) from the same
  // x(0), and its least-squares start predicts better than starting at 0.
  const Model system = random_system(3, 2, 2, 101);
  const Sequence s = simulate(system, 1, 200, 102).episodes[0];
  const Model predictor = one_step_predictor(system);
  Eigen::MatrixXd uy(200, 4);
  uy << s.u, s.y;
  const Eigen::VectorXd x0 = initial_state(predictor, uy, s.y);
  const Eigen::MatrixXd y_hat = free_run(predictor, uy, x0);
  Eigen::VectorXd x = x0;
  for (long t = 0; t < 200; ++t) {
    const Eigen::VectorXd du = s.u.row(t).transpose() - system.u_mean;
    const Eigen::VectorXd pred = system.C * x + system.D * du + system.y_mean;
    EXPECT_LT((y_hat.row(t).transpose() - pred).norm(), 1e-10 * (1 + pred.norm())) << t;
    x = system.A * x + system.B * du + system.K * (s.y.row(t).transpose() - pred);
  }
  const Eigen::MatrixXd from_zero = free_run(predictor, uy, Eigen::VectorXd::Zero(3));
  EXPECT_LT((s.y - y_hat).squaredNorm(), (s.y - from_zero).squaredNorm());
}

TEST(FitPercent, IsNaNForAConstantOutput) {
  const Model m = scalar_model(0.0, 0.0, 1.0, Eigen::MatrixXd::Zero(0, 2));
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
  // evaluate() weighs the outputs by their inverse standard deviations.
  const Eigen::VectorXd weights =
      ((s.y.rowwise() - s.y.colwise().mean()).colwise().squaredNorm() / T)
          .cwiseSqrt()
          .cwiseInverse();
  const Eigen::MatrixXd from_fit = free_run(model, s.u, initial_state(model, s.u, s.y, weights));
  const Eigen::MatrixXd from_zero = free_run(model, s.u, Eigen::VectorXd::Zero(model.n));
  double zero_fit = 0;
  for (int j = 0; j < 2; ++j) {
    const auto k = static_cast<std::size_t>(j);
    EXPECT_NEAR(e.free_run_fit[k], fit_of(s.y.col(j), from_fit.col(j)), 1e-9);
    zero_fit += fit_of(s.y.col(j), from_zero.col(j)) / 2;
  }
  EXPECT_EQ(e.samples, T);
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
  Model m = scalar_model(0.5, 0.0, 0.0, Eigen::MatrixXd::Zero(2, 2));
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

TEST(InitialState, WeightsMakeItIndependentOfTheOutputsUnits) {
  // Output 2 in units 1e6 times smaller: unweighted least squares follows
  // output 2 alone, weighted by the inverse scales it gives the same x0.
  const Model system = random_system(3, 1, 2, 99);
  const Sequence s = episode_from(system, Eigen::Vector3d(2, -1, 3), 100, 0.3, 100);
  Model scaled_system = system;
  Sequence scaled = s;
  scaled_system.C.row(1) *= 1e6;
  scaled_system.D.row(1) *= 1e6;
  scaled_system.y_mean(1) *= 1e6;
  scaled.y.col(1) *= 1e6;
  const Eigen::VectorXd x0 = initial_state(system, s.u, s.y);
  const Eigen::VectorXd same =
      initial_state(scaled_system, scaled.u, scaled.y, Eigen::Vector2d(1, 1e-6));
  EXPECT_LT((same - x0).norm(), 1e-9 * x0.norm());
  const Eigen::VectorXd unweighted = initial_state(scaled_system, scaled.u, scaled.y);
  EXPECT_GT((unweighted - x0).norm(), 1e-3 * x0.norm());
}

TEST(InitialState, WrongSizesAreErrors) {
  const Model system = random_system(2, 1, 2, 97);
  EXPECT_THROW(initial_state(system, Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(5, 2)),
               InputError);
  EXPECT_THROW(initial_state(system, Eigen::MatrixXd::Zero(5, 1), Eigen::MatrixXd::Zero(4, 2)),
               InputError);
  EXPECT_THROW(free_run(system, Eigen::MatrixXd::Zero(5, 1), Eigen::VectorXd::Zero(3)), InputError);
  EXPECT_THROW(initial_state(system, Eigen::MatrixXd::Zero(5, 1), Eigen::MatrixXd::Zero(5, 2),
                             Eigen::VectorXd::Ones(3)),
               InputError);
}

}  // namespace
}  // namespace cvarl::sysid
