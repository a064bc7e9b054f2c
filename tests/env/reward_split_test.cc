// The referee's rewards split by origin, per robot: which module's reward
// each event feeds.
#include <gtest/gtest.h>

#include <vector>

#include "cvarl/env/referee.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::env {
namespace {

// The passer (robot 0) and the shooter (robot 1) on the left half, the ball
// at the centre, out of the shooter's reach.
world::WorldState far_apart(const world::WorldSpec& spec) {
  world::WorldState s;
  s.robots.resize(spec.robots.size());
  s.robots[0].pose = {-1.5, 1.0, 0.0};
  s.robots[1].pose = {-1.5, -1.0, 0.0};
  s.ball = {0.0, 0.0, 0, 0};
  return s;
}

TEST(RewardSplit, AGoalIsTheShootersAPassThePassersACollisionEveryones) {
  const world::WorldSpec spec = world::default_world_spec();  // robot 0 the passer, 1 the shooter
  ASSERT_EQ(spec.robots[0].role, world::Role::Passer);
  ASSERT_EQ(spec.robots[1].role, world::Role::Shooter);
  world::WorldState s = far_apart(spec);
  Referee ref(spec);
  ref.reset(s);
  s.step = 1;
  s.contacts.ball_in_goal = true;
  s.contacts.robot_robot = true;
  std::vector<RobotReward> r(2);
  const Judgement goal = ref.judge(s, r);
  ASSERT_TRUE(goal.events.goal);
  ASSERT_TRUE(goal.events.collision);
  EXPECT_EQ(r[1].task, spec.rewards.goal);
  EXPECT_EQ(r[1].collision, spec.rewards.collision);
  EXPECT_EQ(r[0].task, 0.0);  // a goal is the shooter's
  EXPECT_EQ(r[0].collision, spec.rewards.collision);
  EXPECT_EQ(r[1].total(), spec.rewards.goal + spec.rewards.collision);

  // The passer kicks, then the shooter touches the ball: a pass.
  s = far_apart(spec);
  Referee ref2(spec);
  ref2.reset(s);
  s.step = 1;
  s.contacts.ball_touched_by = 0;
  r.assign(2, RobotReward{});
  ASSERT_FALSE(ref2.judge(s, r).events.pass);
  EXPECT_EQ(r[0].total(), 0.0);
  s.step = 2;
  s.contacts.ball_touched_by = 1;
  const Judgement pass = ref2.judge(s, r);
  ASSERT_TRUE(pass.events.pass);
  ASSERT_FALSE(pass.events.collision);
  EXPECT_EQ(r[0].task, spec.rewards.pass);
  EXPECT_EQ(r[0].collision, 0.0);
  EXPECT_EQ(r[1].task, 0.0);
  EXPECT_EQ(r[1].collision, 0.0);
}

}  // namespace
}  // namespace cvarl::env
