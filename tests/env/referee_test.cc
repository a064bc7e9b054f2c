// The referee on the kinematic world: collisions, goals, balls bouncing
// back into play, passes.
#include "cvarl/env/referee.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::env {
namespace {

using world::Action;
using world::WorldSpec;
using world::WorldState;

struct Tally {
  int goals = 0, passes = 0, collisions = 0, outs = 0, steps = 0;
  std::vector<double> rewards = {0, 0};
  bool terminated = false;
};

// Runs until terminated or `steps`, with fixed actions for the first
// `act_steps` steps and stop after.
Tally play(const WorldSpec& spec, const WorldState& start, std::vector<Action> act, int steps,
           int act_steps = 1 << 30) {
  world::KinematicPhysics physics(spec);
  physics.reset(start, 0);
  Referee ref(spec);
  ref.reset(physics.state());
  Tally t;
  for (int k = 0; k < steps && !t.terminated; ++k) {
    if (k == act_steps) act.assign(act.size(), Action{});
    physics.step(act);
    std::vector<double> r(2, 0.0);
    const Judgement j = ref.judge(physics.state(), r);
    t.goals += j.events.goal;
    t.passes += j.events.pass;
    t.collisions += j.events.collision;
    t.outs += j.events.ball_out;
    t.rewards[0] += r[0];
    t.rewards[1] += r[1];
    t.terminated = j.terminated;
    ++t.steps;
  }
  return t;
}

WorldState start(const WorldSpec& spec) {
  WorldState s;
  s.robots.resize(spec.robots.size());
  s.robots[0].pose = {-1.5, 1.0, 0.0};   // passer
  s.robots[1].pose = {-1.5, -1.0, 0.0};  // shooter
  s.ball = {-1.7, 0.0, 0, 0};
  return s;
}

TEST(Referee, HeadOnApproachRaisesExactlyOneCollision) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  s.robots[0].pose = {-0.6, 0.5, 0.0};
  s.robots[1].pose = {0.6, 0.5, M_PI};
  const Tally t = play(spec, s, {{1, 0}, {1, 0}}, 60);  // they keep pushing after contact
  EXPECT_EQ(t.collisions, 1);
  EXPECT_DOUBLE_EQ(t.rewards[0], spec.rewards.collision);
  EXPECT_DOUBLE_EQ(t.rewards[1], spec.rewards.collision);
  EXPECT_FALSE(t.terminated);
}

TEST(Referee, BackingOffAndMeetingAgainIsASecondCollision) {
  const WorldSpec spec = world::default_world_spec();
  world::KinematicPhysics physics(spec);
  WorldState s = start(spec);
  s.robots[0].pose = {-0.6, 0.5, 0.0};
  s.robots[1].pose = {0.6, 0.5, M_PI};
  physics.reset(s, 0);
  Referee ref(spec);
  ref.reset(physics.state());
  int collisions = 0;
  std::vector<double> r(2);
  for (int round = 0; round < 2; ++round) {
    for (int k = 0; k < 30; ++k) {
      physics.step(std::vector<Action>{{1, 0}, {1, 0}});
      collisions += ref.judge(physics.state(), r).events.collision;
    }
    for (int k = 0; k < 10; ++k) {
      physics.step(std::vector<Action>{{-1, 0}, {-1, 0}});
      collisions += ref.judge(physics.state(), r).events.collision;
    }
  }
  EXPECT_EQ(collisions, 2);
}

TEST(Referee, BallRolledIntoTheMouthScores) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  s.ball = {1.0, 0.3, 1.5, 0.0};
  const Tally t = play(spec, s, {{0, 0}, {0, 0}}, 50);
  EXPECT_EQ(t.goals, 1);
  EXPECT_EQ(t.outs, 0);
  EXPECT_TRUE(t.terminated);
  EXPECT_DOUBLE_EQ(t.rewards[1], spec.rewards.goal);  // the shooter
  EXPECT_DOUBLE_EQ(t.rewards[0], 0.0);
}

// The field has walls all round: a ball rolled past the post bounces off
// the goal-line wall, and play goes on.
TEST(Referee, BallRolledPastThePostBouncesBackIntoPlay) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  s.ball = {1.0, 0.5 * spec.goal.width + 0.02, 1.5, 0.0};
  world::KinematicPhysics physics(spec);
  physics.reset(s, 0);
  Referee ref(spec);
  ref.reset(physics.state());
  bool touched = false, ended = false;
  for (int k = 0; k < 50 && !ended; ++k) {
    physics.step(std::vector<Action>{{0, 0}, {0, 0}});
    touched = touched || physics.state().contacts.ball_hit_goal_line;
    std::vector<double> r(2, 0.0);
    const Judgement j = ref.judge(physics.state(), r);
    ended = j.terminated || j.events.ball_out || j.events.goal;
  }
  EXPECT_TRUE(touched);  // it did reach the goal-line wall
  EXPECT_FALSE(ended);
  // and rolled back into the field
  EXPECT_LT(physics.state().ball.x, 0.5 * spec.field.length - spec.ball.radius - 0.3);
}

TEST(Referee, BallBouncingOffASideWallIsNotOut) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  s.ball = {0.0, 1.0, 0.0, 1.5};
  const Tally t = play(spec, s, {{0, 0}, {0, 0}}, 50);
  EXPECT_EQ(t.outs, 0);
  EXPECT_FALSE(t.terminated);
}

TEST(Referee, BallKickedByThePasserReachingTheShooterIsAPass) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  s.robots[0].pose = {-1.0, 0.0, 0.0};  // passer, ball just ahead of its bumper
  s.robots[1].pose = {0.8, 0.0, M_PI};  // shooter facing it, 1.8 m away
  s.ball = {-1.0 + 0.225 + 0.11 + 0.02, 0.0, 0, 0};
  const Tally t = play(spec, s, {{1, 0}, {0, 0}}, 40, 3);  // one kick, then stop
  EXPECT_EQ(t.passes, 1);
  EXPECT_EQ(t.collisions, 0);
  EXPECT_DOUBLE_EQ(t.rewards[0], spec.rewards.pass);
  EXPECT_DOUBLE_EQ(t.rewards[1], 0.0);
}

TEST(Referee, BallRollingToTheShooterWithoutAPasserTouchIsNoPass) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  s.robots[1].pose = {0.8, 0.0, M_PI};
  s.ball = {-0.5, 0.0, 1.5, 0.0};
  const Tally t = play(spec, s, {{0, 0}, {0, 0}}, 40);
  EXPECT_EQ(t.passes, 0);
}

}  // namespace
}  // namespace cvarl::env
