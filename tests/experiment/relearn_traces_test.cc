// Q(lambda) in the re-learning area ([learn] relearn_lambda), the mean
// spread of relative margins, modules that keep learning after coordination
// (the passer's second turn) and Agent::clone, through the modular agent the
// protocol builds (experiment/agents.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/experiment/agent.h"
#include "modular_fixture.h"

namespace cvarl::experiment {
namespace {

LearnConfig config(double relearn_lambda) {
  LearnConfig c;
  c.bins = 2;  // cells: below / above 0 on each axis
  c.goal_axes = -1;
  c.margin = 0.05;
  c.margin_relative = false;
  c.lambda = 0.0;
  c.relearn_lambda = relearn_lambda;
  return c;
}

Eigen::VectorXd state(double ball, double passer) {
  Eigen::VectorXd x(6);
  x << ball, 1.0, 0.0, 1.0, passer, 1.0;
  return x;
}

// States x1 = (ball < 0, passer < 0) and x2 = (ball > 0, passer < 0): in
// both, the task module wants action 1 (+1) and the avoid module refuses it
// (-0.3), and each refuses the other's choice, so both lie in the
// re-learning area after coordinate(). x3 (passer > 0) is untrained: every
// module is indifferent there, a no-more-learning area.
std::unique_ptr<Agent> conflicted(double relearn_lambda) {
  auto agent = make_modular_agent(testing::three_targets(), world::Role::Shooter,
                                  testing::uniform_samples(3), config(relearn_lambda));
  for (int rep = 0; rep < 20; ++rep) {
    for (double ball : {-0.5, 0.5}) {
      const Eigen::VectorXd x = state(ball, -0.5);
      agent->learn(x, 1, {1.0, -0.3}, x, true, 1);
      agent->learn(x, 2, {0.0, 0.0}, x, true, 1);
      for (int a : {0, 3, 4, 5, 6}) agent->learn(x, a, {0.0, -0.3}, x, true, 1);
    }
  }
  agent->coordinate();
  return agent;
}

// The re-learned value of action a in the combined state of x (NaN if none).
double relearned(const Agent& agent, const Eigen::VectorXd& x, int a) {
  const nlohmann::json rl = agent.to_json()["relearn"];
  const std::uint64_t key = agent.key(x);
  for (size_t k = 0; k < rl["states"].size(); ++k) {
    if (rl["states"][k].get<std::uint64_t>() == key) return rl["values"][k][a].get<double>();
  }
  return std::nan("");
}

TEST(RelearnTraces, AFinalRewardReachesTheEarlierReLearnedDecision) {
  const Eigen::VectorXd x1 = state(-0.5, -0.5), x2 = state(0.5, -0.5);
  double value[2];
  for (int k = 0; k < 2; ++k) {
    auto agent = conflicted(k == 0 ? 0.0 : 0.9);
    ASSERT_NE(agent->key(x1), agent->key(x2));
    // Initial values: the sum of the modules' values, 1 - 0.3 for action 1
    // (the greedy one) and 0 for action 2.
    agent->learn(x1, 1, {0.0, 0.0}, x2, false, 1);
    const double after_first = relearned(*agent, x1, 1);
    agent->learn(x2, 1, {5.0, 0.0}, x2, true, 1);
    value[k] = relearned(*agent, x1, 1) - after_first;
    EXPECT_TRUE(std::isfinite(relearned(*agent, x2, 1)));
  }
  EXPECT_DOUBLE_EQ(value[0], 0.0);  // equation (3): x1 is not touched by x2's update
  // lambda 0.9: x1's pair moves by alpha x delta x gamma lambda, with x2's
  // TD error delta = 5 - 0.7 (its initial value) and x1's learning rate
  // after one visit, max(alpha_min, 2^-alpha_power).
  const LearnConfig c = config(0.9);
  const double delta = 5.0 - 0.7;
  const double alpha_x1 = std::max(LearnConfig::alpha_min, std::pow(2.0, -LearnConfig::alpha_power));
  EXPECT_NEAR(value[1], alpha_x1 * delta * c.gamma * 0.9, 1e-9);
}

TEST(RelearnTraces, ANoMoreLearningAreaCutsThem) {
  const Eigen::VectorXd x1 = state(-0.5, -0.5), x2 = state(0.5, -0.5), x3 = state(0.5, 0.5);
  auto agent = conflicted(0.9);
  agent->learn(x1, 1, {0.0, 0.0}, x3, false, 1);
  const double after_first = relearned(*agent, x1, 1);
  agent->learn(x3, 0, {0.0, 0.0}, x2, false, 1);  // x3: nothing learns, traces end
  EXPECT_TRUE(std::isnan(relearned(*agent, x3, 0)));
  agent->learn(x2, 1, {5.0, 0.0}, x2, true, 1);
  EXPECT_DOUBLE_EQ(relearned(*agent, x1, 1), after_first);
}

TEST(RelearnTraces, AnExploratoryActionCutsWatkinsTraces) {
  const Eigen::VectorXd x1 = state(-0.5, -0.5), x2 = state(0.5, -0.5);
  auto agent = conflicted(0.9);
  agent->learn(x1, 1, {0.0, 0.0}, x2, false, 1);
  const double after_first = relearned(*agent, x1, 1);
  agent->learn(x2, 2, {5.0, 0.0}, x2, true, 1);  // action 2 is not x2's greedy one
  EXPECT_DOUBLE_EQ(relearned(*agent, x1, 1), after_first);
}

TEST(RelearnTraces, LambdaAndRelativeMarginsSurviveTheAgentFile) {
  LearnConfig c = config(0.7);
  c.margin_relative = true;
  auto agent = make_modular_agent(testing::three_targets(), world::Role::Shooter,
                                  testing::uniform_samples(3), c);
  const nlohmann::json j = agent->to_json();
  EXPECT_DOUBLE_EQ(j["relearn_lambda"].get<double>(), 0.7);
  EXPECT_TRUE(j["margin_relative"].get<bool>());
  EXPECT_EQ(load_agent(j, world::Role::Shooter)->to_json(), j);
  nlohmann::json bad = j;
  bad["relearn_lambda"] = 1.5;
  EXPECT_THROW(load_agent(bad, world::Role::Shooter), InputError);
  bad = j;
  bad["margin_relative"] = "mean";
  EXPECT_THROW(load_agent(bad, world::Role::Shooter), InputError);
}

// The avoid module's values: 0 in two of its three cells, a spread of 0.3
// in the third. Its relative margin is the mean spread's share, 0.5 x 0.3 /
// 3 (a median would be 0, and the module would object to any value noise).
TEST(MarginSpread, MeanSeesTheRareCellsWhereAModuleCares) {
  {
    LearnConfig c = config(0.0);
    c.bins = 3;  // terciles, near -1/3 and 1/3
    c.margin_relative = true;
    c.margin = 0.5;
    auto agent = make_modular_agent(testing::three_targets(), world::Role::Shooter,
                                    testing::uniform_samples(3), c);
    for (double ball : {-0.7, 0.7}) {
      for (double passer : {-0.7, 0.0, 0.7}) {
        const Eigen::VectorXd x = state(ball, passer);
        for (int a = 0; a < 7; ++a) {
          const bool bad = passer < -0.5 && a == 1;
          agent->learn(x, a, {0.0, bad ? -0.3 : 0.0}, x, true, 1);
        }
      }
    }
    agent->coordinate();
    const std::vector<double> m =
        agent->to_json()["options"]["module_margins"].get<std::vector<double>>();
    ASSERT_EQ(m.size(), 2u);
    EXPECT_NEAR(m[1], 0.5 * 0.3 / 3, 1e-9);
  }
}

// The value of action a in the task module's (i = 0) cell of x.
double module_value(const Agent& agent, int i, const Eigen::VectorXd& x, int a) {
  const nlohmann::json m = agent.to_json()["modules"][static_cast<size_t>(i)];
  // The task module reads the ball axis and its visibility: cell = ball bin
  // (2 bins) + 2 x visibility bin, visibility always 1.
  const int cell = (x[0] > 0 ? 1 : 0) + 2;
  return m["q_table"]["values"][static_cast<size_t>(cell)][static_cast<size_t>(a)].get<double>();
}

TEST(RelearnModules, CoordinatedModulesStayFrozenUnlessTheyKeepLearning) {
  const Eigen::VectorXd x1 = state(-0.5, -0.5);
  for (bool keep : {false, true}) {
    auto agent = conflicted(0.0);
    if (keep) agent->keep_modules_learning();
    const double before = module_value(*agent, 0, x1, 2);
    agent->learn(x1, 2, {1.0, 0.0}, x1, true, 1);  // the task module had 0 for action 2
    const double after = module_value(*agent, 0, x1, 2);
    if (!keep) {
      EXPECT_DOUBLE_EQ(after, before);
      continue;
    }
    // At the schedule's floor, not at alpha = 1, even though a transferred
    // table starts with no visits.
    EXPECT_NEAR(after, before + LearnConfig::alpha_min * (1.0 - before), 1e-12);
    EXPECT_TRUE(agent->to_json()["modules_learn"].get<bool>());
    EXPECT_EQ(load_agent(agent->to_json(), world::Role::Shooter)->to_json(), agent->to_json());
  }
}

TEST(RelearnModules, AFreshTransferStartsAtTheFloorLearningRate) {
  const LearnConfig c = config(0.0);
  auto agent = make_modular_agent(testing::three_targets(), world::Role::Shooter,
                                  testing::uniform_samples(3), c);
  agent->coordinate();
  agent->keep_modules_learning();
  const Eigen::VectorXd x = state(0.5, 0.5);
  agent->learn(x, 3, {1.0, 0.0}, x, true, 1);
  EXPECT_NEAR(module_value(*agent, 0, x, 3), 0.05, 1e-12);  // 0 + 0.05 x (1 - 0)
}

// Agent::clone (each restart of a turn starts from one): the copy is what
// load_agent(to_json()) gives, and learning on it leaves the original alone.
TEST(AgentClone, IsTheSavedAgentAndIndependentOfTheOriginal) {
  const std::unique_ptr<Agent> agent = conflicted(0.9);
  const nlohmann::json before = agent->to_json();
  const std::unique_ptr<Agent> copy = agent->clone();
  EXPECT_EQ(copy->to_json(), before);
  EXPECT_EQ(copy->to_json(), load_agent(before, world::Role::Shooter)->to_json());
  const Eigen::VectorXd x = state(-0.5, -0.5);
  for (int rep = 0; rep < 5; ++rep) copy->learn(x, 1, {1.0, 0.0}, x, true, 1);
  EXPECT_NE(copy->to_json(), before);   // the copy learned
  EXPECT_EQ(agent->to_json(), before);  // the original did not
}

}  // namespace
}  // namespace cvarl::experiment
