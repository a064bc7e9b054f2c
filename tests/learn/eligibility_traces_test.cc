// Q(lambda) traces: with lambda = 0 nothing but equation (3) happens; with
// lambda > 0 a terminal reward reaches every earlier decision of the trial
// by alpha * delta * (gamma lambda)^(steps back); replacing traces; clear().
#include "cvarl/learn/eligibility_traces.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cvarl/core/error.h"

namespace cvarl::learn {
namespace {

QLearnerOptions constant_alpha(double alpha, double gamma) {
  QLearnerOptions o;
  o.gamma = gamma;
  o.alpha.kind = LearningRateSchedule::Kind::kConstant;
  o.alpha.alpha0 = alpha;
  o.alpha.alpha_min = 0.0;
  return o;
}

// A chain 0 -> 1 -> 2 -> goal (reward 1), action 1 each time; decision k
// held `steps[k]` control steps. Returns the table after one trial.
QTable run_chain(double lambda, const int steps[3]) {
  const double alpha = 0.5, gamma = 0.9;
  QTable q(3, kNumActions);
  QLearner learner(3, kNumActions, constant_alpha(alpha, gamma));
  EligibilityTraces tr(lambda);
  for (int s = 0; s < 3; ++s) {
    const bool last = s == 2;
    double delta = learner.update(q, s, 1, last ? 1.0 : 0.0, last ? s : s + 1,
                                  last ? StepEnd::kTerminated : StepEnd::kContinue, steps[s]);
    tr.propagate(q, learner, s, 1, delta, std::pow(gamma * lambda, steps[s]));
  }
  tr.clear();
  EXPECT_EQ(tr.size(), 0);
  return q;
}

TEST(EligibilityTraces, LambdaZeroIsOneStepQLearning) {
  const int steps[3] = {1, 1, 1};
  QTable q = run_chain(0.0, steps);
  EXPECT_EQ(q.value(0, 1), 0.0);  // the reward moved one decision back only
  EXPECT_EQ(q.value(1, 1), 0.0);
  EXPECT_EQ(q.value(2, 1), 0.5);
}

TEST(EligibilityTraces, TerminalRewardReachesEveryEarlierDecision) {
  const int steps[3] = {2, 3, 1};
  const double lambda = 0.8, gl = 0.9 * 0.8;
  QTable q = run_chain(lambda, steps);
  // delta at the goal is 1 (all values 0 before); decision 1 is 3 steps
  // back, decision 0 is 3 + 2 steps back.
  EXPECT_DOUBLE_EQ(q.value(2, 1), 0.5);
  EXPECT_DOUBLE_EQ(q.value(1, 1), 0.5 * std::pow(gl, 3));
  EXPECT_DOUBLE_EQ(q.value(0, 1), 0.5 * std::pow(gl, 5));
  for (int a = 0; a < kNumActions; ++a) {  // other actions untouched
    if (a != 1) {
      EXPECT_EQ(q.value(0, a), 0.0);
    }
  }
}

TEST(EligibilityTraces, RevisitedPairReplacesItsTrace) {
  QTable q(2, kNumActions);
  QLearner learner(2, kNumActions, constant_alpha(0.5, 1.0));
  EligibilityTraces tr(1.0);
  double d = learner.update(q, 0, 0, 0.0, 1, StepEnd::kContinue);
  tr.propagate(q, learner, 0, 0, d, 1.0);
  d = learner.update(q, 1, 0, 0.0, 0, StepEnd::kContinue);
  tr.propagate(q, learner, 1, 0, d, 1.0);
  d = learner.update(q, 0, 0, 0.0, 1, StepEnd::kContinue);  // (0, 0) again
  tr.propagate(q, learner, 0, 0, d, 1.0);
  EXPECT_EQ(tr.size(), 2);  // one trace per pair, not three
  // A terminal reward of 1 from (1, 0): delta 1; (0, 0) gets alpha * 1 * 1
  // once (its trace was reset to 1, not accumulated to 2).
  d = learner.update(q, 1, 0, 1.0, 1, StepEnd::kTerminated);
  tr.propagate(q, learner, 1, 0, d, 1.0);
  EXPECT_DOUBLE_EQ(q.value(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(q.value(0, 0), 0.5);
}

TEST(EligibilityTraces, FadedTracesAreDropped) {
  QTable q(4, kNumActions);
  QLearner learner(4, kNumActions, constant_alpha(0.5, 0.5));
  EligibilityTraces tr(0.5);
  for (int s = 0; s < 4; ++s) {
    double d = learner.update(q, s, 0, 0.0, s, StepEnd::kContinue);
    tr.propagate(q, learner, s, 0, d, std::pow(0.25, 3));  // 1/64 per decision
  }
  EXPECT_EQ(tr.size(), 1);  // 1/64^2 < kCutoff: only the newest is left
}

TEST(EligibilityTraces, LambdaOutsideTheUnitIntervalIsAnInputError) {
  EXPECT_THROW(EligibilityTraces(-0.1), InputError);
  EXPECT_THROW(EligibilityTraces(1.5), InputError);
  EXPECT_THROW(EligibilityTraces(std::nan("")), InputError);
}

// Watkins: the same chain with action 1 greedy everywhere (Q(s, 1) seeded
// above the rest), but decision 1 takes action 2. The goal's TD error then
// reaches decisions 1 and 2 only: the traces of decision 0 were cut when the
// exploratory action was taken, so Q(0, 1) is what one-step Q gives it. A
// greedy run credits decision 0 as well.
TEST(EligibilityTraces, WatkinsCutsTheTracesAtANonGreedyAction) {
  const double alpha = 0.5, gamma = 0.9;
  auto run = [&](int action1, double lambda) {
    QTable q(3, kNumActions);
    for (int s = 0; s < 3; ++s) q.value(s, 1) = 0.01;
    QLearner learner(3, kNumActions, constant_alpha(alpha, gamma));
    EligibilityTraces tr(lambda);
    const int actions[3] = {1, action1, 1};
    for (int s = 0; s < 3; ++s) {
      const bool last = s == 2;
      const bool greedy = q.best_action(s) == actions[s];
      const double delta = learner.update(q, s, actions[s], last ? 1.0 : 0.0, last ? s : s + 1,
                                          last ? StepEnd::kTerminated : StepEnd::kContinue, 1);
      tr.propagate(q, learner, s, actions[s], delta, gamma * lambda, greedy);
    }
    return q;
  };
  const QTable one_step = run(2, 0.0);
  const QTable cut = run(2, 0.8);
  EXPECT_DOUBLE_EQ(cut.value(0, 1), one_step.value(0, 1));  // cut at decision 1
  EXPECT_GT(cut.value(1, 2), one_step.value(1, 2) + 0.01);  // the exploratory pair is credited
  EXPECT_GT(cut.value(2, 1), 0.0);
  // All greedy: nothing is cut, and the goal reaches decision 0 by
  // alpha x delta x (gamma lambda)^2 on top of one-step Q.
  const QTable greedy = run(1, 0.8);
  const QTable greedy_one_step = run(1, 0.0);
  EXPECT_GT(greedy.value(0, 1), greedy_one_step.value(0, 1) + 0.01);
}

}  // namespace
}  // namespace cvarl::learn
