// Q-learning: equation (3) exactly, terminal versus truncated bootstrapping,
// the learning-rate schedules, and convergence to the known optimal values
// of a small chain MDP.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cvarl/core/error.h"
#include "cvarl/core/random.h"
#include "cvarl/learn/q_learner.h"
#include "cvarl/learn/q_table.h"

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

QTable two_state_table() {
  QTable q(2, kNumActions);
  q.set(0, 2, 0.5);
  const double next[kNumActions] = {0.1, 0.7, -0.2, 0.3, 0.0, 0.65, -1.0};
  for (int a = 0; a < kNumActions; ++a) q.set(1, a, next[a]);
  return q;
}

TEST(QLearning, SingleUpdateIsEquationThreeExactly) {
  QTable q = two_state_table();
  QLearner learner(2, kNumActions, constant_alpha(0.25, 0.9));
  const double expected = (1.0 - 0.25) * 0.5 + 0.25 * (0.3 + 0.9 * 0.7);
  double td = learner.update(q, 0, 2, 0.3, 1, StepEnd::kContinue);
  EXPECT_EQ(q.value(0, 2), expected);
  EXPECT_EQ(td, (0.3 + 0.9 * 0.7) - 0.5);
  // Only (0, 2) changed.
  QTable ref = two_state_table();
  ref.set(0, 2, expected);
  EXPECT_EQ(q, ref);
  EXPECT_EQ(learner.visits(0, 2), 1u);
  EXPECT_EQ(learner.num_updates(), 1);
}

// No NaN or infinity ever reaches a Q table. An update
// whose target is not finite (a NaN reward, an infinite bootstrap, a sum
// that overflows) is refused before anything changes.
TEST(QLearning, ANonFiniteTargetNeverReachesTheTable) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    double r, boot;
    StepEnd end;
  } cases[] = {{nan, 0.0, StepEnd::kContinue},   {inf, 0.0, StepEnd::kTerminated},
               {-inf, 0.0, StepEnd::kTruncated}, {0.0, nan, StepEnd::kContinue},
               {0.0, inf, StepEnd::kTruncated},  {1.7e308, 1.7e308, StepEnd::kContinue}};
  for (const auto& c : cases) {
    QTable q = two_state_table();
    QLearner learner(2, kNumActions, constant_alpha(0.25, 1.0));
    EXPECT_THROW(learner.update_with_bootstrap(q, 0, 2, c.r, c.boot, c.end), RunError)
        << c.r << " " << c.boot;
    EXPECT_EQ(q, two_state_table());
    EXPECT_EQ(learner.visits(0, 2), 0u);
    EXPECT_EQ(learner.num_updates(), 0);
  }
  // The same through update(): the bootstrap is the table's own maximum.
  QTable q = two_state_table();
  QLearner learner(2, kNumActions, constant_alpha(0.25, 0.9));
  EXPECT_THROW(learner.update(q, 0, 2, nan, 1, StepEnd::kContinue), RunError);
  EXPECT_TRUE(q.all_finite());
  // A terminal update ignores the bootstrap, so an infinite one is no error.
  EXPECT_NO_THROW(learner.update_with_bootstrap(q, 0, 2, 1.0, inf, StepEnd::kTerminated));
  EXPECT_TRUE(q.all_finite());
}

TEST(QLearning, TerminationDoesNotBootstrapButTruncationDoes) {
  QTable terminated = two_state_table();
  QTable truncated = two_state_table();
  QLearner l1(2, kNumActions, constant_alpha(0.25, 0.9));
  QLearner l2(2, kNumActions, constant_alpha(0.25, 0.9));
  l1.update(terminated, 0, 2, 1.0, 1, StepEnd::kTerminated);
  l2.update(truncated, 0, 2, 1.0, 1, StepEnd::kTruncated);
  EXPECT_EQ(terminated.value(0, 2), 0.75 * 0.5 + 0.25 * 1.0);
  EXPECT_EQ(truncated.value(0, 2), 0.75 * 0.5 + 0.25 * (1.0 + 0.9 * 0.7));
  EXPECT_EQ(end_of(true, true), StepEnd::kTerminated);
  EXPECT_EQ(end_of(false, true), StepEnd::kTruncated);
  EXPECT_EQ(end_of(false, false), StepEnd::kContinue);
}

TEST(QLearning, VisitCountScheduleDecaysPerStateAction) {
  QLearnerOptions o;
  o.gamma = 0.5;
  o.alpha = {LearningRateSchedule::Kind::kVisitCount, 1.0, 0.8, 0.1, 1e4};
  QTable q(2, kNumActions);
  QLearner learner(2, kNumActions, o);
  EXPECT_EQ(learner.next_alpha(0, 0), 1.0);
  // First update: alpha = 1 replaces the value by the target.
  learner.update(q, 0, 0, 2.0, 0, StepEnd::kTerminated);
  EXPECT_EQ(q.value(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(learner.next_alpha(0, 0), std::pow(2.0, -0.8));
  EXPECT_EQ(learner.next_alpha(0, 1), 1.0);  // other actions untouched
  learner.update(q, 0, 0, 0.0, 0, StepEnd::kTerminated);
  EXPECT_DOUBLE_EQ(q.value(0, 0), (1.0 - std::pow(2.0, -0.8)) * 2.0);
  // The floor.
  EXPECT_EQ(o.alpha.alpha(1000000, 0), 0.1);
  LearningRateSchedule g{LearningRateSchedule::Kind::kGlobalDecay, 0.5, 1.0, 0.0, 100.0};
  EXPECT_DOUBLE_EQ(g.alpha(0, 100), 0.25);
}

// A 5-state chain 0-1-2-3-4: action 1 moves right, action 0 moves left
// (state 0 stays), the other actions stay. Entering 4 gives reward 1 and
// ends the episode. V*(s) = gamma^(3 - s) for s < 4 and
//   Q*(s, right) = gamma^(3 - s), Q*(s, left) = gamma V*(max(s - 1, 0)),
//   Q*(s, stay) = gamma V*(s).
struct Chain {
  static constexpr int kStates = 5;
  static constexpr double kGamma = 0.9;
  static double v_star(int s) { return std::pow(kGamma, 3 - s); }
  static double q_star(int s, int a) {
    if (a == 1) return v_star(s);
    if (a == 0) return kGamma * v_star(s > 0 ? s - 1 : 0);
    return kGamma * v_star(s);
  }
  static int next(int s, int a) {
    if (a == 1) return s + 1;
    if (a == 0) return s > 0 ? s - 1 : 0;
    return s;
  }
};

TEST(QLearning, ReachesTheOptimalValuesOfAChain) {
  QLearnerOptions o;
  o.gamma = Chain::kGamma;  // default visit-count schedule
  QTable q(Chain::kStates, kNumActions);
  QLearner learner(Chain::kStates, kNumActions, o);
  std::mt19937_64 rng(7);
  for (int episode = 0; episode < 3000; ++episode) {
    int s = uniform_int(rng, 4);
    for (int t = 0; t < 30; ++t) {
      int a = uniform_int(rng, kNumActions);  // off-policy: uniform behaviour
      int s2 = Chain::next(s, a);
      bool terminal = s2 == 4;
      learner.update(q, s, a, terminal ? 1.0 : 0.0, s2, end_of(terminal, t == 29));
      if (terminal) break;
      s = s2;
    }
  }
  double worst = 0.0;
  for (int s = 0; s < 4; ++s) {
    for (int a = 0; a < kNumActions; ++a) {
      worst = std::max(worst, std::abs(q.value(s, a) - Chain::q_star(s, a)));
    }
    EXPECT_EQ(q.best_action(s), 1) << "state " << s;
    EXPECT_NEAR(q.max_value(s), Chain::v_star(s), 1e-3);
  }
  EXPECT_LT(worst, 1e-3);
  // The terminal state is never updated.
  EXPECT_EQ(q.max_value(4), 0.0);
  EXPECT_EQ(learner.state_visits(4), 0u);
}

TEST(QLearning, OptionsAreValidated) {
  QLearnerOptions o;
  o.gamma = 1.5;
  EXPECT_THROW(QLearner(2, 7, o), InputError);
  o.gamma = 0.9;
  o.alpha.alpha0 = 0.0;
  EXPECT_THROW(QLearner(2, 7, o), InputError);
}

}  // namespace
}  // namespace cvarl::learn
