// Kinematics of the computer-simulation world: 4-wheel-steering turning
// radius, ball rolling and bouncing, robots kept apart and inside, robots
// sliding along walls.
#include "cvarl/world/kinematic_physics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cvarl/core/random.h"
#include "cvarl/world/robot_body.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::world {
namespace {

WorldState parked_state(const WorldSpec& spec) {
  WorldState s;
  s.robots.resize(spec.robots.size());
  s.robots[0].pose = {-1.5, 1.0, 0.0};
  s.robots[1].pose = {-1.5, -1.0, 0.0};
  s.ball = {1.7, 1.3, 0, 0};
  return s;
}

// Circumradius of three points.
double circumradius(double ax, double ay, double bx, double by, double cx, double cy) {
  const double a = std::hypot(bx - cx, by - cy);
  const double b = std::hypot(ax - cx, ay - cy);
  const double c = std::hypot(ax - bx, ay - by);
  const double area2 = std::abs((bx - ax) * (cy - ay) - (cx - ax) * (by - ay));
  return a * b * c / (2.0 * area2);
}

TEST(KinematicPhysics, TurningRadiusMatchesFourWheelSteering) {
  const WorldSpec spec = default_world_spec();
  const RobotSpec& rs = spec.robots[0];
  const double expected = rs.wheelbase / (2.0 * std::tan(rs.steer_limit));
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  s.robots[0].pose = {0.0, -0.3, 0.0};
  s.robots[0].speed = rs.top_speed;
  s.robots[0].steer = rs.steer_limit;
  physics.reset(s, 0);
  const std::vector<Action> act = {{1, 1}, {0, 0}};
  std::vector<Pose> path = {physics.state().robots[0].pose};
  const double period = 2 * M_PI * expected / rs.top_speed;
  const int steps = static_cast<int>(std::ceil(period / spec.control_period));
  for (int k = 0; k < steps; ++k) {
    physics.step(act);
    path.push_back(physics.state().robots[0].pose);
  }
  const int third = steps / 3;
  const double measured = circumradius(path[0].x, path[0].y, path[third].x, path[third].y,
                                       path[2 * third].x, path[2 * third].y);
  EXPECT_NEAR(measured, expected, 1e-9);
  // Turning left (phi = +1): the centre is on the robot's left, at (0, -0.3 + R).
  for (const Pose& p : path) EXPECT_NEAR(std::hypot(p.x, p.y - (-0.3 + expected)), expected, 1e-9);
  // After a full period the heading has turned by 2 pi: back near the start.
  const double overshoot = steps * spec.control_period - period;
  EXPECT_NEAR(std::hypot(path.back().x - path[0].x, path.back().y - path[0].y),
              2 * expected * std::sin(0.5 * overshoot * rs.top_speed / expected), 1e-9);
}

// The cached heading pair is rotated each substep instead of recomputed
// from theta: after 20 000 substeps of turning it must still be a unit
// rotation (the path stays on the circle) and agree with theta (each
// step's chord points along theta at mid-step).
TEST(KinematicPhysics, CachedHeadingStaysOnTheta) {
  const WorldSpec spec = default_world_spec();
  const RobotSpec& rs = spec.robots[0];
  const double radius = rs.wheelbase / (2.0 * std::tan(rs.steer_limit));
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  s.robots[0].pose = {0.0, -0.3, 0.4};
  s.robots[0].speed = rs.top_speed;
  s.robots[0].steer = rs.steer_limit;
  physics.reset(s, 0);
  const double cx = -radius * std::sin(0.4), cy = -0.3 + radius * std::cos(0.4);
  const std::vector<Action> act = {{1, 1}, {0, 0}};
  const int steps = 20000 / spec.substeps;
  for (int k = 0; k < steps; ++k) {
    const Pose before = physics.state().robots[0].pose;
    physics.step(act);
    const Pose& p = physics.state().robots[0].pose;
    ASSERT_NEAR(std::hypot(p.x - cx, p.y - cy), radius, 1e-9) << "step " << k;
    const double mid = before.theta + 0.5 * std::remainder(p.theta - before.theta, 2 * M_PI);
    ASSERT_NEAR(std::remainder(std::atan2(p.y - before.y, p.x - before.x) - mid, 2 * M_PI), 0.0,
                1e-9)
        << "step " << k;
  }
}

TEST(KinematicPhysics, SpeedAndSteerFollowCommandsWithRateLimits) {
  const WorldSpec spec = default_world_spec();
  const RobotSpec& rs = spec.robots[0];
  KinematicPhysics physics(spec);
  physics.reset(parked_state(spec), 0);
  const std::vector<Action> act = {{1, -1}, {-1, 0}};
  physics.step(act);
  EXPECT_NEAR(physics.state().robots[0].speed, std::min(rs.top_speed, rs.accel * 0.1), 1e-12);
  EXPECT_NEAR(physics.state().robots[0].steer, -std::min(rs.steer_limit, rs.steer_rate * 0.1),
              1e-12);
  EXPECT_LT(physics.state().robots[1].speed, 0.0);
  for (int k = 0; k < 20; ++k) physics.step(act);
  EXPECT_DOUBLE_EQ(physics.state().robots[0].speed, rs.top_speed);
  EXPECT_DOUBLE_EQ(physics.state().robots[0].steer, -rs.steer_limit);
}

TEST(KinematicPhysics, BallStopsAfterVSquaredOverTwoDecel) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  const double v = 1.0;
  s.ball = {-1.5, 0.0, v * 0.8, v * 0.6};  // diagonal, speed v
  physics.reset(s, 0);
  const std::vector<Action> stop(2);
  for (int k = 0; k < 40; ++k) physics.step(stop);
  const BallState& b = physics.state().ball;
  EXPECT_EQ(b.vx, 0.0);
  EXPECT_EQ(b.vy, 0.0);
  const double expected = v * v / (2 * spec.ball.deceleration);
  EXPECT_NEAR(std::hypot(b.x + 1.5, b.y), expected, 1e-9);
}

TEST(KinematicPhysics, BallBouncesOffSideWallWithRestitution) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  s.ball = {0.0, 1.2, 0.0, 1.0};
  physics.reset(s, 0);
  const std::vector<Action> stop(2);
  for (int k = 0; k < 5; ++k) physics.step(stop);
  const BallState& b = physics.state().ball;
  EXPECT_LT(b.vy, 0.0);
  EXPECT_LE(b.y, 0.5 * spec.field.width - spec.ball.radius);
  // Speed after the bounce is restitution times the speed at impact (minus rolling).
  EXPECT_LT(-b.vy, spec.ball.restitution * 1.0);
  EXPECT_GT(-b.vy, spec.ball.restitution * (1.0 - 0.5 * spec.ball.deceleration) - 0.2);
}

TEST(KinematicPhysics, FrontBumperKicksTheBall) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  s.robots[0].pose = {-1.0, 0.0, 0.0};
  s.robots[0].speed = spec.robots[0].top_speed;
  s.ball = {-1.0 + 0.5 * spec.robots[0].length + spec.ball.radius + 0.01, 0.0, 0, 0};
  physics.reset(s, 0);
  const std::vector<Action> act = {{1, 0}, {0, 0}};
  physics.step(act);
  EXPECT_EQ(physics.state().contacts.ball_touched_by, 0);
  EXPECT_GT(physics.state().ball.vx, spec.robots[0].top_speed + spec.ball.kick_speed - 0.05);
  EXPECT_NEAR(physics.state().ball.vy, 0.0, 1e-12);
}

// A ball rolling onto a body's corner along its diagonal touches it at the
// farthest any ball touches a body, the body's circumradius plus the ball's
// radius from its centre: the contact tests' bounding circles must keep it.
TEST(KinematicPhysics, ABallRollingOntoACornerAlongTheDiagonalBouncesOff) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  const RobotSpec& r = spec.robots[0];
  s.robots[0].pose = {0.0, 0.0, 0.3};
  const double diag = std::atan2(r.width, r.length) + 0.3;  // centre -> front-left corner
  const double reach = 0.5 * std::hypot(r.length, r.width) + spec.ball.radius;
  const double ux = std::cos(diag), uy = std::sin(diag);
  s.ball = {(reach + 0.002) * ux, (reach + 0.002) * uy, -0.1 * ux, -0.1 * uy};  // 1 cm a step
  physics.reset(s, 0);
  physics.step(std::vector<Action>(2));
  const BallState& b = physics.state().ball;
  EXPECT_EQ(physics.state().contacts.ball_touched_by, 0);
  EXPECT_GT(b.vx * ux + b.vy * uy, 0.0);  // going away from the corner
  EXPECT_GE(std::hypot(b.x, b.y), reach - 1e-9);
}

TEST(KinematicPhysics, RobotsNeverOverlapOrLeaveTheField) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  s.robots[0].pose = {-0.5, 0.0, 0.0};
  s.robots[1].pose = {0.5, 0.1, M_PI};
  physics.reset(s, 0);
  Rng rng(7);
  std::vector<Action> act(2);
  int touching_steps = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 8 == 0)
      for (auto& a : act) a = kActions[uniform_int(rng, kNumActions)];
    if (k % 200 < 40) act = {{1, 0}, {1, 0}};  // drive into each other / walls
    physics.step(act);
    const WorldState& w = physics.state();
    touching_steps += w.contacts.robot_robot ? 1 : 0;
    const BodyBox a = body_box(spec.robots[0], w.robots[0].pose);
    const BodyBox b = body_box(spec.robots[1], w.robots[1].pose);
    ASSERT_LT(box_penetration(a, b).depth, 1e-3) << "step " << k;  // wedged: < 1 mm
    for (const BodyBox& box : {a, b}) {
      ASSERT_LE(std::abs(box.cx) + extent_x(box), 0.5 * spec.field.length + 1e-9);
      ASSERT_LE(std::abs(box.cy) + extent_y(box), 0.5 * spec.field.width + 1e-9);
    }
    ASSERT_LE(std::abs(w.ball.y), 0.5 * spec.field.width - spec.ball.radius + 1e-9);
  }
  EXPECT_GT(touching_steps, 0);  // the scenario did make them meet
}

// Robot 0 drives straight at heading theta from (0, 1.0) for 30 steps
// (1.4 m at up to 0.5 m/s; the wall y = +1.5 is 0.24-0.5 m ahead of it).
RobotState drive_at_wall(double theta) {
  WorldSpec spec = default_world_spec();
  spec.field.corner_fillet = 0.0;  // square corners: the slide ends at x = +2, not on a fillet
  KinematicPhysics physics(spec);
  WorldState s = parked_state(spec);
  s.robots[0].pose = {0.0, 1.0, theta};
  physics.reset(s, 0);
  const std::vector<Action> act = {{1, 0}, {0, 0}};
  for (int k = 0; k < 30; ++k) physics.step(act);
  return physics.state().robots[0];
}

// A robot driving into a wall keeps its speed and slides along it, at any
// angle: the wall takes only the motion along its normal.
TEST(KinematicPhysics, ARobotDrivingIntoAWallSlidesAlongIt) {
  for (const double theta : {1.2, 0.5}) {  // 0.37 and 1.07 rad from the wall's normal
    const RobotState r = drive_at_wall(theta);
    EXPECT_NEAR(r.speed, 0.5, 1e-12) << theta;
    const BodyBox b = body_box(default_world_spec().robots[0], r.pose);
    EXPECT_NEAR(b.cy + extent_y(b), 1.5, 1e-9) << theta;  // against the wall
  }
  EXPECT_GT(drive_at_wall(1.2).pose.x, 0.45);  // 0.51 m, where it met the wall at 0.09 m
  EXPECT_GT(drive_at_wall(0.5).pose.x, 1.1);   // 1.4 m x cos(0.5)
}

}  // namespace
}  // namespace cvarl::world
