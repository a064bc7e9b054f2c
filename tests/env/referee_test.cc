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
  int goals = 0, passes = 0, clean_passes = 0, collisions = 0, outs = 0, steps = 0;
  bool ball_hit_wall = false;  // the physics reported the ball at a wall in some step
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
    std::vector<RobotReward> r(2);
    const Judgement j = ref.judge(physics.state(), r);
    t.goals += j.events.goal;
    t.passes += j.events.pass;
    t.clean_passes += j.events.clean_pass;
    t.ball_hit_wall = t.ball_hit_wall || physics.state().contacts.ball_hit_wall;
    t.collisions += j.events.collision;
    t.outs += j.events.ball_out;
    t.rewards[0] += r[0].total();
    t.rewards[1] += r[1].total();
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
  std::vector<RobotReward> r(2);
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
    std::vector<RobotReward> r(2);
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
  EXPECT_EQ(t.clean_passes, 1);  // straight into the shooter's view, off no wall
  EXPECT_FALSE(t.ball_hit_wall);
  EXPECT_EQ(t.collisions, 0);
  EXPECT_DOUBLE_EQ(t.rewards[0], spec.rewards.pass);
  EXPECT_DOUBLE_EQ(t.rewards[1], 0.0);
}

// The same kick with the shooter turned away: the ball reaches its back.
TEST(Referee, APassReachingTheShootersBackIsNotClean) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  s.robots[0].pose = {-1.0, 0.0, 0.0};
  s.robots[1].pose = {0.8, 0.0, 0.0};  // facing the goal, its back to the passer
  s.ball = {-1.0 + 0.225 + 0.11 + 0.02, 0.0, 0, 0};
  const Tally t = play(spec, s, {{1, 0}, {0, 0}}, 40, 3);
  EXPECT_EQ(t.passes, 1);
  EXPECT_EQ(t.clean_passes, 0);
  EXPECT_FALSE(t.ball_hit_wall);
}

// A bank shot: the passer kicks the ball into the side wall y = +1.5 and
// it rebounds to a shooter that faces it. The pass counts, and is not clean.
TEST(Referee, APassOffASideWallIsNotClean) {
  const WorldSpec spec = world::default_world_spec();
  WorldState s = start(spec);
  const double heading = M_PI / 4, d = 0.225 + 0.11 + 0.02;
  s.robots[0].pose = {-1.2, 0.6, heading};
  s.ball = {-1.2 + d * std::cos(heading), 0.6 + d * std::sin(heading), 0, 0};
  s.robots[1].pose = {0.95, 0.59, 2.6};  // on the rebound's line, facing it
  world::KinematicPhysics physics(spec);
  physics.reset(s, 0);
  Referee ref(spec);
  ref.reset(physics.state());
  int passes = 0, clean = 0;
  bool wall_before_pass = false, in_view_at_pass = false;
  for (int k = 0; k < 60 && passes == 0; ++k) {
    physics.step(std::vector<Action>{k < 3 ? Action{1, 0} : Action{}, Action{}});
    std::vector<RobotReward> r(2);
    const Judgement j = ref.judge(physics.state(), r);
    wall_before_pass = wall_before_pass || physics.state().contacts.ball_hit_wall;
    passes += j.events.pass;
    clean += j.events.clean_pass;
    if (j.events.pass) {
      // The ball's centre seen from the shooter's camera: inside the view,
      // so the wall is what makes the pass unclean.
      const world::WorldState& w = physics.state();
      const world::Pose& p = w.robots[1].pose;
      const double cx = p.x + spec.camera.forward * std::cos(p.theta);
      const double cy = p.y + spec.camera.forward * std::sin(p.theta);
      const double bearing =
          std::remainder(std::atan2(w.ball.y - cy, w.ball.x - cx) - p.theta, 2 * M_PI);
      in_view_at_pass = std::abs(bearing) <= 0.5 * spec.camera.hfov;
    }
  }
  EXPECT_EQ(passes, 1);
  EXPECT_TRUE(wall_before_pass);
  EXPECT_TRUE(in_view_at_pass);
  EXPECT_EQ(clean, 0);
}

// The referee's rules on hand-made states (the contacts as a world would
// report them): a passer's touch, then steps of the ball on its way, then
// the ball within reach of the shooter at (1, 0).
class RefereeCleanPass : public ::testing::Test {
 protected:
  RefereeCleanPass() : spec_(world::default_world_spec()), ref_(spec_) {}

  WorldState state(double bx, double by, double shooter_theta) const {
    WorldState s;
    s.robots.resize(2);
    s.robots[0].pose = {-1.0, 0.0, 0.0};
    s.robots[1].pose = {1.0, 0.0, shooter_theta};
    s.ball = {bx, by, 0, 0};
    return s;
  }
  // Judges one step; returns its events.
  world::Events judge(WorldState s, int touched_by, bool hit_wall, bool wall_after_touch) {
    s.contacts.ball_touched_by = touched_by;
    s.contacts.ball_hit_wall = hit_wall;
    s.contacts.ball_wall_after_touch = wall_after_touch;
    std::vector<RobotReward> r(2);
    return ref_.judge(s, r).events;
  }
  // A pass along y = `y_end` to a shooter heading `theta`, the ball touching
  // a wall in the middle step when `wall`.
  world::Events pass(double theta, bool wall, double y_end = 0.0) {
    ref_.reset(state(-0.6, 0.0, theta));
    const world::Events kick = judge(state(-0.6, 0.0, theta), 0, false, false);
    EXPECT_FALSE(kick.pass);
    const world::Events way = judge(state(0.0, 0.5 * y_end, theta), -1, wall, wall);
    EXPECT_FALSE(way.pass);
    // 0.5 m from the shooter's centre: 0.275 m from its front face (reach 0.21 m) ...
    EXPECT_FALSE(judge(state(0.5, y_end, theta), -1, false, false).pass);
    // ... then 0.7 m ahead of its camera, within reach.
    return judge(state(0.7, y_end, theta), -1, false, false);
  }

  WorldSpec spec_;
  Referee ref_;
};

TEST_F(RefereeCleanPass, FromInFrontWithoutAWallIsClean) {
  const world::Events e = pass(M_PI, false);
  EXPECT_TRUE(e.pass);
  EXPECT_TRUE(e.clean_pass);
}

TEST_F(RefereeCleanPass, OffAWallFirstIsAPassButNotClean) {
  const world::Events e = pass(M_PI, true);
  EXPECT_TRUE(e.pass);
  EXPECT_FALSE(e.clean_pass);
}

TEST_F(RefereeCleanPass, FromBehindIsAPassButNotClean) {
  const world::Events e = pass(0.0, false);  // the shooter faces away from the ball
  EXPECT_TRUE(e.pass);
  EXPECT_FALSE(e.clean_pass);
}

// The view's edge: hfov / 2 either side of the heading, from the camera
// 0.15 m ahead of the body centre (the shooter's body reaches 0.225 m).
TEST_F(RefereeCleanPass, TheFieldOfViewIsMeasuredFromTheCamera) {
  const double half = 0.5 * spec_.camera.hfov;
  const double camera_x = 1.0 - spec_.camera.forward;  // the shooter faces -x
  // Ball centres 0.2 m ahead of the camera (within reach of the body), just
  // inside and just outside the edge.
  for (const auto& [angle, clean] : {std::pair{half - 0.02, true}, std::pair{half + 0.02, false}}) {
    ref_.reset(state(-0.6, 0.0, M_PI));
    judge(state(-0.6, 0.0, M_PI), 0, false, false);
    const double bx = camera_x - 0.2, by = 0.2 * std::tan(angle);
    const world::Events e = judge(state(bx, by, M_PI), -1, false, false);
    EXPECT_TRUE(e.pass) << angle;
    EXPECT_EQ(e.clean_pass, clean) << angle;
  }
}

// A wall touched in the passer's step before its touch does not count; one
// after it does; a wall in the step the shooter touches the ball does.
TEST_F(RefereeCleanPass, AWallCountsOnlyAfterThePassersTouch) {
  ref_.reset(state(-0.6, 0.0, M_PI));
  judge(state(-0.6, 0.0, M_PI), 0, true, false);  // off the wall, then kicked
  EXPECT_TRUE(judge(state(0.7, 0.0, M_PI), -1, false, false).clean_pass);

  ref_.reset(state(-0.6, 0.0, M_PI));
  judge(state(-0.6, 0.0, M_PI), 0, true, true);  // kicked into the wall in the same step
  const world::Events after = judge(state(0.7, 0.0, M_PI), -1, false, false);
  EXPECT_TRUE(after.pass);
  EXPECT_FALSE(after.clean_pass);

  ref_.reset(state(-0.6, 0.0, M_PI));
  judge(state(-0.6, 0.0, M_PI), 0, false, false);
  const world::Events touched = judge(state(0.7, 0.0, M_PI), 1, true, false);  // shooter touch
  EXPECT_TRUE(touched.pass);
  EXPECT_FALSE(touched.clean_pass);
  // A second kick by the passer starts a fresh record.
  judge(state(0.0, 0.0, M_PI), 0, false, false);
  EXPECT_TRUE(judge(state(0.7, 0.0, M_PI), -1, false, false).clean_pass);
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
