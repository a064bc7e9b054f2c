#include "cvarl/sysid/estimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

Model fitted(int lag) {
  const Model truth = random_system(3, 2, 2, 31);
  IdentifyOptions opt;
  opt.min_lag = opt.max_lag = lag;
  return identify(simulate(truth, 2, 2000, 32), opt).model;
}

TEST(OnlineEstimator, StateIsZeroThenTheWindowFormulaThenTheRecursion) {
  const Model model = fitted(4);
  const Model truth = random_system(3, 2, 2, 31);
  const Sequence s = simulate(truth, 1, 50, 33).episodes[0];
  OnlineEstimator est(model);
  EXPECT_EQ(est.dim(), model.n);
  Eigen::VectorXd x_prev;
  for (long t = 0; t < 20; ++t) {
    const Eigen::VectorXd y = s.y.row(t).transpose(), u = s.u.row(t).transpose();
    const Eigen::VectorXd x = est.state();
    if (t < model.l) {
      EXPECT_EQ(x.norm(), 0.0) << "t=" << t;
    } else if (t == model.l) {
      const Eigen::VectorXd w = window_state(model, s.u, s.y, t);
      EXPECT_LT((x - w).norm(), 1e-12 * (1 + w.norm()));
    }
    const Eigen::VectorXd e = y - model.y_mean - model.C * x;
    const Eigen::VectorXd decision = est.observe(y);
    EXPECT_LT((decision - (model.A * x + model.K * e)).norm(), 1e-12 * (1 + decision.norm()));
    est.commit(u);
    if (t >= model.l) {
      const Eigen::VectorXd du = u - model.u_mean;
      const Eigen::VectorXd next = model.A * x + model.B * du + model.K * (e - model.D * du);
      EXPECT_LT((est.state() - next).norm(), 1e-12 * (1 + next.norm()));
    }
  }
  est.reset();
  EXPECT_EQ(est.steps(), 0);
  EXPECT_EQ(est.state().norm(), 0.0);
}

// ahead(pending) is the decision state the estimator itself would reach
// after committing the pending inputs, if every later output were the one
// its model predicts (C x + D (u - u_mean) + y_mean, then C x + y_mean for
// the last, mean-action decision): the innovation-free prediction.
TEST(OnlineEstimator, AheadIsTheDecisionStateAfterThePendingInputsWithNoInnovation) {
  const Model model = fitted(3);
  ASSERT_GT(model.D.cwiseAbs().maxCoeff(), 0.0);  // the D term is exercised
  const Model truth = random_system(3, 2, 2, 31);
  const Sequence s = simulate(truth, 1, 40, 35).episodes[0];
  OnlineEstimator est(model);
  double moved = 0;
  for (long t = 0; t < 30; ++t) {
    const Eigen::VectorXd y = s.y.row(t).transpose(), u = s.u.row(t).transpose();
    const Eigen::VectorXd decision = est.observe(y);
    EXPECT_EQ(est.ahead({}), decision);
    if (t > model.l) {
      for (long k = 1; k <= 3; ++k) {
        std::vector<Eigen::VectorXd> pending;
        for (long j = 0; j < k; ++j) pending.push_back(s.u.row(t + 1 + j).transpose());
        const Eigen::VectorXd predicted = est.ahead(pending);
        OnlineEstimator twin = est;
        for (long j = 0; j < k; ++j) {
          twin.commit(pending[static_cast<size_t>(j)]);
          const Eigen::VectorXd x = twin.state();
          Eigen::VectorXd y_next = model.C * x + model.y_mean;
          if (j + 1 < k) y_next += model.D * (pending[static_cast<size_t>(j + 1)] - model.u_mean);
          twin.observe(y_next);
        }
        const Eigen::VectorXd expect = twin.ahead({});
        EXPECT_LT((predicted - expect).norm(), 1e-12 * (1 + expect.norm()))
            << "t=" << t << " k=" << k;
        moved = std::max(moved, (predicted - decision).norm());
      }
    }
    // ahead() leaves the estimator as it was: the recursion goes on exactly.
    const Eigen::VectorXd x = est.state();
    const Eigen::VectorXd e = y - model.y_mean - model.C * x;
    const Eigen::VectorXd du = u - model.u_mean;
    est.commit(u);
    if (t >= model.l) {
      const Eigen::VectorXd next = model.A * x + model.B * du + model.K * (e - model.D * du);
      EXPECT_LT((est.state() - next).norm(), 1e-12 * (1 + next.norm()));
    }
  }
  EXPECT_GT(moved, 1e-3);  // the prediction differs from the current decision state
  EXPECT_THROW(est.ahead({model.u_mean}), InputError);  // after commit, before observe
  est.observe(Eigen::VectorXd::Zero(model.q));
  EXPECT_THROW(est.ahead({Eigen::VectorXd::Zero(model.m + 1)}), InputError);
}

TEST(OnlineEstimator, WrongSizesAndOrderAreErrors) {
  const Model model = fitted(2);
  OnlineEstimator est(model);
  EXPECT_THROW(est.commit(Eigen::VectorXd::Zero(model.m)), InputError);  // before observe
  EXPECT_THROW(est.observe(Eigen::VectorXd::Zero(model.q + 1)), InputError);
  est.observe(Eigen::VectorXd::Zero(model.q));
  EXPECT_THROW(est.commit(Eigen::VectorXd::Zero(model.m + 1)), InputError);
}

TEST(Evaluate, TrueSystemOneStepErrorIsTheNoiseFloor) {
  // The true model with its exact steady-state predictor: the one-step MSE is
  // trace(R)/q up to sampling error (~ sqrt(2/N) relative).
  Model truth = random_system(2, 1, 2, 41);
  truth.l = 1;
  truth.state_map = Eigen::MatrixXd::Zero(2, 3);
  const Dataset data = simulate(truth, 2, 20000, 42);
  const PredictionErrors err = evaluate(truth, data);
  const double floor = truth.R.trace() / 2;
  EXPECT_NEAR(err.one_step_total / floor, 1.0, 0.04);
  EXPECT_GT(err.free_run_total, err.one_step_total);
  EXPECT_EQ(err.samples, 2 * 20000);
}

}  // namespace
}  // namespace cvarl::sysid
