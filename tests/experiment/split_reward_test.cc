// split_reward: which module's reward each event feeds, per robot.
#include <gtest/gtest.h>

#include "cvarl/experiment/protocol.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::experiment {
namespace {

TEST(SplitReward, AGoalIsTheShootersAPassThePassersACollisionEveryones) {
  const world::WorldSpec spec = world::default_world_spec();  // robot 0 the passer, 1 the shooter
  world::Events e;
  e.goal = true;
  e.collision = true;
  const StepReward passer = split_reward(spec, 0, e), shooter = split_reward(spec, 1, e);
  EXPECT_DOUBLE_EQ(shooter.task, spec.rewards.goal);
  EXPECT_DOUBLE_EQ(shooter.collision, spec.rewards.collision);
  EXPECT_DOUBLE_EQ(passer.task, 0.0);  // a goal is the shooter's
  EXPECT_DOUBLE_EQ(passer.collision, spec.rewards.collision);
  e = world::Events{};
  e.pass = true;
  EXPECT_DOUBLE_EQ(split_reward(spec, 0, e).task, spec.rewards.pass);
  EXPECT_DOUBLE_EQ(split_reward(spec, 0, e).collision, 0.0);
  EXPECT_DOUBLE_EQ(split_reward(spec, 1, e).task, 0.0);
}

}  // namespace
}  // namespace cvarl::experiment
