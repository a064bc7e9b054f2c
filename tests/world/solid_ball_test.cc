// [world.ball] solid: the simulation's ball as MuJoCo's is. A robot cannot
// push a ball through a wall (it stalls against it, the ball stays), and
// the bumper kicks once per touch, only above kKickMinSpeed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/robot_body.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::world {
namespace {

// Robot 0 at (x0, 0) facing +x, robot 1 parked far away, the ball at
// (ball_x, 0) at rest.
WorldState scene(double x0, double ball_x) {
  WorldState s;
  s.robots.resize(2);
  s.robots[0].pose = {x0, 0.8, 0.0};
  s.robots[1].pose = {-1.5, -1.0, 0.0};
  s.ball = {ball_x, 0.8, 0, 0};
  return s;
}

struct Outcome {
  RobotState robot;
  BallState ball;
};

// `rest` steps standing still, then `steps` driving forward.
Outcome drive(bool solid, const WorldState& start, int steps, int rest = 0) {
  WorldSpec spec = default_world_spec();
  spec.ball.solid = solid;
  KinematicPhysics physics(spec);
  physics.reset(start, 0);
  const std::vector<Action> stand = {{0, 0}, {0, 0}}, act = {{1, 0}, {0, 0}};
  for (int k = 0; k < rest; ++k) physics.step(stand);
  for (int k = 0; k < steps; ++k) physics.step(act);
  return {physics.state().robots[0], physics.state().ball};
}

// A robot driving head-on into a ball at rest against the wall x = +2
// (y = 0.8, outside the goal mouth): with a solid ball it stalls a ball's
// diameter from the wall and the ball stays there; with the paper's bumper
// it pushes through, the ball squeezed out sideways, and reaches the wall.
TEST(SolidBall, ARobotCannotPushABallThroughAWall) {
  const WorldSpec spec = default_world_spec();
  const double rad = spec.ball.radius;
  const double half_length = 0.5 * spec.robots[0].length;
  const double wall = 0.5 * spec.field.length;
  const WorldState start = scene(1.0, wall - rad);
  const Outcome held = drive(true, start, 40);  // 2 m of driving at most
  EXPECT_EQ(held.robot.speed, 0.0);
  EXPECT_NEAR(held.robot.pose.x + half_length, wall - 2 * rad, 0.002);
  EXPECT_NEAR(held.ball.x, wall - rad, 1e-9);
  EXPECT_NEAR(held.ball.y, 0.8, 0.002);
  // The paper's bumper: the robot drives on to the wall at full speed, the
  // ball (held by the wall) inside its front.
  const Outcome through = drive(false, start, 40);
  EXPECT_GT(through.robot.pose.x + half_length, wall - 1e-9);
  EXPECT_NEAR(through.robot.speed, spec.robots[0].top_speed, 1e-12);
}

// Reversing from a pinned ball frees the robot, and the ball stays put.
TEST(SolidBall, BackingOffFromAPinnedBallIsFree) {
  WorldSpec spec = default_world_spec();
  spec.ball.solid = true;
  KinematicPhysics physics(spec);
  physics.reset(scene(1.0, 0.5 * spec.field.length - spec.ball.radius), 0);
  const std::vector<Action> on = {{1, 0}, {0, 0}}, back = {{-1, 0}, {0, 0}};
  for (int k = 0; k < 40; ++k) physics.step(on);
  const double pinned_x = physics.state().robots[0].pose.x;
  for (int k = 0; k < 10; ++k) physics.step(back);
  EXPECT_LT(physics.state().robots[0].pose.x, pinned_x - 0.2);
  EXPECT_LT(std::abs(physics.state().ball.vx), 0.5);  // it only rolls off the wall's bounce
}

// A robot standing a control period with its bumper on a ball at rest,
// then driving on: the solid ball's kicker is disarmed by the touch and
// stays so while the bumper pushes the ball (at most (1 + restitution)
// times the robot's speed); the paper's bumper kicks it away at once.
TEST(SolidBall, TheKickerFiresOncePerTouchAndOnlyAboveItsSpeed) {
  const WorldSpec spec = default_world_spec();
  const double touching = 0.5 * spec.robots[0].length + spec.ball.radius;
  const WorldState start = scene(0.0, touching - 1e-4);
  const Outcome pushed = drive(true, start, 2, 1);
  EXPECT_GT(pushed.ball.vx, 0.0);
  EXPECT_LT(pushed.ball.vx, (1 + spec.ball.restitution) * spec.robots[0].top_speed);
  const Outcome kicked = drive(false, start, 2, 1);
  EXPECT_GT(kicked.ball.vx, spec.ball.kick_speed - 0.1);  // less the rolling since
  // Driving at full speed into a ball 0.3 m ahead: one kick, at least the
  // robot's speed plus kick_speed, in both models.
  const WorldState ahead = scene(0.0, touching + 0.3);
  for (bool solid : {true, false}) {
    const Outcome o = drive(solid, ahead, 10);
    EXPECT_GT(o.ball.vx, spec.ball.kick_speed + 0.4) << solid;
  }
}

TEST(SolidBall, IsReadFromTheConfigAndOffByDefault) {
  EXPECT_FALSE(default_world_spec().ball.solid);
  const WorldSpec s = world_spec_from_toml(toml::parse("[world.ball]\nsolid = true\n"), "x");
  EXPECT_TRUE(s.ball.solid);
}

}  // namespace
}  // namespace cvarl::world
