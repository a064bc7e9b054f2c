// split_reward: which module's reward each event feeds, per robot.
#include <gtest/gtest.h>

#include "cvarl/experiment/protocol.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::experiment {
namespace {

TEST(SplitReward, AWallStepIsATaskPenaltyToThatRobotAlone) {
  world::WorldSpec spec = world::default_world_spec();  // robot 0 the passer, 1 the shooter
  spec.rewards.wall = -0.02;
  world::Events e;
  e.goal = true;
  e.collision = true;
  e.at_wall = 2u;  // the shooter
  const StepReward passer = split_reward(spec, 0, e), shooter = split_reward(spec, 1, e);
  EXPECT_DOUBLE_EQ(shooter.task, spec.rewards.goal - 0.02);
  EXPECT_DOUBLE_EQ(shooter.collision, spec.rewards.collision);
  EXPECT_DOUBLE_EQ(passer.task, 0.0);  // a goal is the shooter's; the wall was not the passer's
  EXPECT_DOUBLE_EQ(passer.collision, spec.rewards.collision);
  e = world::Events{};
  e.pass = true;
  e.at_wall = 1u;
  EXPECT_DOUBLE_EQ(split_reward(spec, 0, e).task, spec.rewards.pass - 0.02);
  EXPECT_DOUBLE_EQ(split_reward(spec, 1, e).task, 0.0);
  spec.rewards.wall = 0.0;  // the paper's rewards: a wall costs nothing
  EXPECT_DOUBLE_EQ(split_reward(spec, 0, e).task, spec.rewards.pass);
}

}  // namespace
}  // namespace cvarl::experiment
