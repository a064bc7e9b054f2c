// [world.field] corner_fillet in both physics: a ball rolled into a corner
// along the diagonal comes back off the fillet's line, a robot driving into
// the corner stops at it, and square corners (0) let both reach deeper.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/world/corner_fillets.h"
#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/mujoco_mjcf.h"
#include "cvarl/world/mujoco_physics.h"
#include "cvarl/world/spec_toml.h"
#include "vision/real_fixture.h"

namespace cvarl::world {
namespace {

using testing::state_with;
using testing::two_robot_spec;

constexpr double kFillet = 0.5;

// The +x+y corner's fillet (its line whatever spec.field.corner_fillet is).
CornerFillet corner_pp(const WorldSpec& spec) {
  FieldSpec f = spec.field;
  f.corner_fillet = kFillet;
  return corner_fillets(f)[0];
}

struct BallRun {
  double deepest = -1e9;   // the ball's furthest reach past the fillet's line, m
  double speed_in = 0.0;   // its speed towards the corner in the last period before the bounce
  double speed_out = 0.0;  // its speed away from the corner after the bounce, m/s
};

// The ball starts 1 m from the +x+y corner along the diagonal, rolling at
// it at 1.5 m/s; the robots are parked far away. 30 control periods.
template <class Physics>
BallRun roll_into_corner(Physics& p, const WorldSpec& spec) {
  const CornerFillet f = corner_pp(spec);
  const double hx = 0.5 * spec.field.length, hy = 0.5 * spec.field.width;
  WorldState s = state_with({-1.5, -1.0, 0}, {-1.5, 0.0, 0}, hx - 0.9, hy - 0.9);
  s.ball.vx = 1.5 * f.ux;
  s.ball.vy = 1.5 * f.uy;
  p.reset(s, 1);
  const Action stop[2] = {};
  BallRun run;
  for (int t = 0; t < 30; ++t) {
    const double before = p.state().ball.vx * f.ux + p.state().ball.vy * f.uy;
    p.step(stop);
    const BallState& b = p.state().ball;
    run.deepest = std::max(run.deepest, fillet_depth(f, b.x, b.y, spec.ball.radius));
    const double towards = b.vx * f.ux + b.vy * f.uy;
    if (before > 0 && towards < 0) {  // the period of the bounce
      run.speed_in = before;
      run.speed_out = -towards;
    }
  }
  return run;
}

WorldSpec filleted(WorldSpec spec) {
  spec.field.corner_fillet = kFillet;
  return spec;
}

WorldSpec squared(WorldSpec spec) {
  spec.field.corner_fillet = 0.0;
  return spec;
}

TEST(CornerFillet, AKinematicBallRollingIntoACornerComesBackOffTheFillet) {
  const WorldSpec spec = filleted(default_world_spec());
  KinematicPhysics p(spec);
  const BallRun run = roll_into_corner(p, spec);
  EXPECT_LE(run.deepest, 1e-9);
  // 1.5 m/s less 0.35 m/s^2 over the 0.81 m to the line: about 1.3 m/s in,
  // the restitution's 0.6 of it back out, less at most a period's rolling.
  EXPECT_GT(run.speed_in, 1.2);
  EXPECT_NEAR(run.speed_out / run.speed_in, spec.ball.restitution, 0.05);
  // With square corners the ball reaches past where the fillet would be.
  const WorldSpec square = squared(default_world_spec());
  KinematicPhysics q(square);
  EXPECT_GT(roll_into_corner(q, square).deepest, 0.05);
}

TEST(CornerFillet, AMujocoBallRollingIntoACornerComesBackOffTheFillet) {
  const WorldSpec spec = filleted(two_robot_spec());
  MujocoPhysics p(spec, RealSpec{});
  const BallRun run = roll_into_corner(p, spec);
  // Soft contacts: the ball sinks into the plate by a few millimetres.
  EXPECT_LE(run.deepest, 0.01);
  // As off a straight wall (MujocoPhysics.WallsAndRobotsBounce...): the
  // restitution within 0.15 over a control period.
  EXPECT_GT(run.speed_in, 1.0);
  EXPECT_NEAR(run.speed_out / run.speed_in, spec.ball.restitution, 0.15);
  const WorldSpec square = squared(two_robot_spec());
  MujocoPhysics q(square, RealSpec{});
  EXPECT_GT(roll_into_corner(q, square).deepest, 0.05);
}

// Robot 0 starts 1 m from the +x+y corner, facing it, and drives at it for
// 40 periods. Returns its body's furthest reach past the fillet's line and
// whether it was reported at a wall in the last period.
template <class Physics>
std::pair<double, bool> drive_into_corner(Physics& p, const WorldSpec& spec) {
  const CornerFillet f = corner_pp(spec);
  const double hx = 0.5 * spec.field.length, hy = 0.5 * spec.field.width;
  p.reset(state_with({hx - 1.2, hy - 1.2, std::atan2(f.uy, f.ux)}, {-1.5, -1.0, 0}, -1.0, 0.0), 1);
  const Action a[2] = {{1, 0}, {0, 0}};
  double deepest = -1e9;
  for (int t = 0; t < 40; ++t) {
    p.step(a);
    deepest =
        std::max(deepest, fillet_depth(f, body_box(spec.robots[0], p.state().robots[0].pose)));
  }
  return {deepest, (p.state().contacts.robots_at_wall & 1u) != 0};
}

TEST(CornerFillet, AKinematicRobotDrivingIntoACornerStopsAtTheFillet) {
  const WorldSpec spec = filleted(default_world_spec());
  KinematicPhysics p(spec);
  const auto [deepest, at_wall] = drive_into_corner(p, spec);
  EXPECT_LE(deepest, 1e-9);
  EXPECT_GT(deepest, -0.01) << "it never reached the fillet";
  EXPECT_TRUE(at_wall);
  const WorldSpec square = squared(default_world_spec());
  KinematicPhysics q(square);
  EXPECT_GT(drive_into_corner(q, square).first, 0.05);
}

TEST(CornerFillet, AMujocoRobotDrivingIntoACornerStopsAtTheFillet) {
  const WorldSpec spec = filleted(two_robot_spec());
  MujocoPhysics p(spec, RealSpec{});
  const auto [deepest, at_wall] = drive_into_corner(p, spec);
  EXPECT_LE(deepest, 0.01);
  EXPECT_GT(deepest, -0.02) << "it never reached the fillet";
  EXPECT_TRUE(at_wall);
  const WorldSpec square = squared(two_robot_spec());
  MujocoPhysics q(square, RealSpec{});
  EXPECT_GT(drive_into_corner(q, square).first, 0.05);
}

TEST(CornerFillet, TheMjcfHasFourFilletWallsOnlyWhenAsked) {
  auto count = [](const std::string& xml) {
    int n = 0;
    for (size_t at = xml.find("name=\"wall_fillet_"); at != std::string::npos;
         at = xml.find("name=\"wall_fillet_", at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(count(field_mjcf(filleted(two_robot_spec()), RealSpec{})), 4);
  EXPECT_EQ(count(field_mjcf(squared(two_robot_spec()), RealSpec{})), 0);
}

WorldSpec from_text(const std::string& text) {
  return world_spec_from_toml(toml::parse(std::string_view(text), std::string_view("x.toml")),
                              "x.toml");
}

TEST(CornerFillet, AConfigFilletBeyondTheGoalPostsIsRejected) {
  // Default field: width 3, goal 1.2, so at most 0.9 m.
  EXPECT_DOUBLE_EQ(from_text("[world.field]\ncorner_fillet = 0.9\n").field.corner_fillet, 0.9);
  EXPECT_DOUBLE_EQ(from_text("[world.field]\ncorner_fillet = 0\n").field.corner_fillet, 0.0);
  for (const char* v : {"0.95", "-0.1"}) {
    try {
      from_text(std::string("[world.field]\ncorner_fillet = ") + v + "\n");
      ADD_FAILURE() << v << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("field.corner_fillet"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[0, 0.9]"), std::string::npos) << e.what();
    }
  }
  try {
    from_text("[world.field]\ncorner_fillet = nan\n");
    ADD_FAILURE() << "nan accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field.corner_fillet"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cvarl::world
