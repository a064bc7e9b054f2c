// [learn] module_holds (experiment/agents.cc): "combined" gives each module
// one transition per robot decision; "own" lets a module's transition run on
// while its own cell and the action stay the same, so a module does not
// bootstrap from its own cell when only another module's cell changed.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/experiment/agent.h"
#include "modular_fixture.h"

namespace cvarl::experiment {
namespace {

// Ball, goal and passer, one axis each (modular_fixture.h): with 2 bins a
// module's cell is "below / above 0" of its target's axis.
// alpha = max(0.5, 1 / (1 + visits)): 1 at a pair's first update, 0.5 after.
std::unique_ptr<Agent> shooter(const std::string& holds) {
  LearnConfig c;
  c.bins = 2;
  c.goal_axes = -1;  // the shoot module reads the ball alone, avoid the passer
  c.lambda = 0.0;
  c.alpha_min = 0.5;
  c.alpha_power = 1.0;
  c.module_holds = holds;
  return make_modular_agent(testing::three_targets(), world::Role::Shooter,
                            testing::uniform_samples(5), c);
}

Eigen::VectorXd state(double ball, double passer) {
  Eigen::VectorXd x(6);
  x << ball, 1.0, 0.0, 1.0, passer, 1.0;
  return x;
}

// The shoot module's value of action a where the ball is on side `ball`
// (its cell: the ball bin + 2 x the visibility bin, visibility always 1).
double shoot_value(const Agent& agent, double ball, int a) {
  const nlohmann::json q = agent.to_json()["modules"][0]["q_table"]["values"];
  return q[static_cast<size_t>((ball > 0 ? 1 : 0) + 2)][static_cast<size_t>(a)].get<double>();
}

const double kGamma = LearnConfig{}.gamma;

// The passer crosses 0 (the avoid module's cell changes, so the robot
// decides again and learns) while the ball stays on its side; then a goal.
TEST(ModuleHolds, OwnLearnsOneTransitionOverTheWholeHoldOfItsCell) {
  const Eigen::VectorXd x1 = state(-0.5, -0.5), x1b = state(-0.5, 0.5), x2 = state(0.5, 0.5);
  for (const char* holds : {"combined", "own"}) {
    auto agent = shooter(holds);
    ASSERT_NE(agent->key(x1), agent->key(x1b));
    agent->learn(x1, 1, {0.0, 0.0}, x1b, false, 3);
    agent->learn(x1b, 1, {1.0, 0.0}, x2, true, 2);
    agent->end_trial();
    if (std::string(holds) == "combined") {
      // 0 after the first update (a bootstrap from its own zeros), then
      // halfway to the goal's 1.
      EXPECT_DOUBLE_EQ(shoot_value(*agent, -0.5, 1), 0.5);
    } else {
      // One update at alpha 1: the goal 3 steps after the hold began.
      EXPECT_NEAR(shoot_value(*agent, -0.5, 1), std::pow(kGamma, 3), 1e-12);
    }
  }
}

// A robot that stands where nothing moves but the passer: with "combined"
// its stop bootstraps 60 steps at a time from the best value of its own
// cell; with "own" it is learned once at the trial's end, 120 steps on.
TEST(ModuleHolds, AStopHeldToTheTrialsEndIsWorthTheWholeWaitDiscounted) {
  const Eigen::VectorXd x1 = state(-0.5, -0.5), x1b = state(-0.5, 0.5);
  for (const char* holds : {"combined", "own"}) {
    auto agent = shooter(holds);
    agent->learn(x1, 3, {1.0, 0.0}, x1, true, 1);  // action 3 scores from here: value 1
    agent->end_trial();
    ASSERT_DOUBLE_EQ(shoot_value(*agent, -0.5, 3), 1.0);
    agent->learn(x1, 0, {0.0, 0.0}, x1b, false, 60);
    agent->learn(x1b, 0, {0.0, 0.0}, x1, false, 60);
    if (std::string(holds) == "combined") {
      agent->end_trial();
      // gamma^60 x 1 at the first update; the second keeps it there.
      EXPECT_NEAR(shoot_value(*agent, -0.5, 0), std::pow(kGamma, 60), 1e-12);
    } else {
      EXPECT_DOUBLE_EQ(shoot_value(*agent, -0.5, 0), 0.0);  // still held: nothing learned
      agent->end_trial();
      EXPECT_NEAR(shoot_value(*agent, -0.5, 0), std::pow(kGamma, 120), 1e-12);
    }
  }
}

// Another action in the same cell ends the hold: the first action learns
// from the state where the second began, the second goes on to the goal.
TEST(ModuleHolds, AnotherActionInTheSameCellEndsTheHold) {
  const Eigen::VectorXd x1 = state(-0.5, -0.5), x1b = state(-0.5, 0.5), x2 = state(0.5, 0.5);
  auto agent = shooter("own");
  agent->learn(x1, 1, {0.5, 0.0}, x1b, false, 3);
  EXPECT_DOUBLE_EQ(shoot_value(*agent, -0.5, 1), 0.0);
  agent->learn(x1b, 2, {0.25, 0.0}, x2, false, 1);
  // Action 1: its reward 0.5 and gamma^3 x the cell's best (0) then.
  EXPECT_DOUBLE_EQ(shoot_value(*agent, -0.5, 1), 0.5);
  // Action 2: its own reward; x2's cell has learned nothing.
  EXPECT_DOUBLE_EQ(shoot_value(*agent, -0.5, 2), 0.25);
  // The avoid module's cell (the passer's side) changed at the first step
  // and not at the second: action 1 is learned there, action 2 is held to
  // the trial's end. Its cells: the passer bin + 2.
  auto avoid_visits = [&](int cell, int a) {
    return agent->to_json()["modules"][1]["learner"]["visits"][cell][a].get<int>();
  };
  EXPECT_EQ(avoid_visits(2, 1), 1);
  EXPECT_EQ(avoid_visits(3, 2), 0);
  agent->end_trial();
  EXPECT_EQ(avoid_visits(3, 2), 1);
}

TEST(ModuleHolds, TheRuleSurvivesTheAgentFileAndABadOneIsAnError) {
  auto agent = shooter("own");
  const nlohmann::json j = agent->to_json();
  EXPECT_EQ(j["module_holds"], "own");
  EXPECT_EQ(load_agent(j, world::Role::Shooter)->to_json(), j);
  EXPECT_FALSE(shooter("combined")->to_json().contains("module_holds"));
  nlohmann::json bad = j;
  bad["module_holds"] = "sideways";
  EXPECT_THROW(load_agent(bad, world::Role::Shooter), InputError);
  // A loaded agent keeps the rule: a step in which no module's cell
  // changes is held, not learned ("combined" would count a visit).
  auto loaded = load_agent(j, world::Role::Shooter);
  loaded->learn(state(-0.5, -0.5), 1, {0.0, 0.0}, state(-0.5, -0.4), false, 3);
  EXPECT_EQ(loaded->to_json(), j);
  auto combined = shooter("combined");
  const nlohmann::json before = combined->to_json();
  combined->learn(state(-0.5, -0.5), 1, {0.0, 0.0}, state(-0.5, -0.4), false, 3);
  EXPECT_NE(combined->to_json(), before);
}

}  // namespace
}  // namespace cvarl::experiment
