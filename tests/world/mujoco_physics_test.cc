// The MuJoCo world: reproducibility, 4-wheel steering, the ball's rolling
// friction, contacts, robots at walls and the actuation gap.
#include "cvarl/world/mujoco_physics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "cvarl/world/mujoco_mjcf.h"
#include "vision/real_fixture.h"

namespace cvarl::world {
namespace {

// Each test starts from the real world without its configured gap and sets
// the part it checks.
using testing::neutral_real;
using testing::state_with;
using testing::two_robot_spec;

std::uint64_t state_hash(const MujocoPhysics& p) {
  const mjModel* m = p.model();
  const mjData* d = p.data();
  std::string bytes(reinterpret_cast<const char*>(d->qpos), sizeof(mjtNum) * m->nq);
  bytes.append(reinterpret_cast<const char*>(d->qvel), sizeof(mjtNum) * m->nv);
  return std::hash<std::string>{}(bytes);
}

std::uint64_t run(const RealSpec& real, std::uint64_t seed, int action_offset) {
  MujocoPhysics p(two_robot_spec(), real);
  p.reset(state_with({-1, 0, 0}, {1, 0.5, 2.0}, 0.3, -0.2), seed);
  for (int t = 0; t < 40; ++t) {
    const Action a[2] = {kActions[(t / 5 + action_offset) % kNumActions],
                         kActions[(t / 7) % kNumActions]};
    p.step(a);
  }
  return state_hash(p);
}

TEST(MujocoPhysics, StepsReproduciblyForASeed) {
  RealSpec real = neutral_real();
  real.motor_noise = 0.1;
  const std::uint64_t h = run(real, 11, 0);
  EXPECT_EQ(h, run(real, 11, 0));
  EXPECT_NE(h, run(real, 11, 1));  // another action sequence
  EXPECT_NE(h, run(real, 12, 0));  // another seed draws other motor noise
}

TEST(MujocoPhysics, ControlPeriodIsAWholeNumberOfSteps) {
  MujocoPhysics p(two_robot_spec(), neutral_real());
  EXPECT_EQ(p.substeps(), 20);  // 0.1 s / 0.005 s
  EXPECT_NEAR(p.model()->opt.timestep * p.substeps(), 0.1, 1e-12);
}

// Drives robot 0 for `steps` control periods with action `a` from the origin.
Pose drive(const Action& a, int steps, const RealSpec& real = neutral_real()) {
  MujocoPhysics p(two_robot_spec(), real);
  p.reset(state_with({0, 0, 0}, {-1.5, 1.2, 0}, -1.5, -1.2), 1);
  const Action acts[2] = {a, Action{}};
  for (int t = 0; t < steps; ++t) p.step(acts);
  return p.state().robots[0].pose;
}

TEST(MujocoPhysics, FourWheelSteeringTurnsTheCommandedWay) {
  const Pose straight = drive({1, 0}, 20);
  EXPECT_GT(straight.x, 0.7);  // 2 s at up to 0.5 m/s, after ramping up
  EXPECT_LT(straight.x, 1.05);
  EXPECT_NEAR(straight.y, 0.0, 0.02);
  EXPECT_NEAR(straight.theta, 0.0, 0.02);
  const Pose left = drive({1, 1}, 15);
  EXPECT_GT(left.theta, 0.5);
  EXPECT_GT(left.y, 0.1);
  const Pose right = drive({1, -1}, 15);
  EXPECT_LT(right.theta, -0.5);
  EXPECT_LT(right.y, -0.1);
  const Pose back_left = drive({-1, 1}, 15);
  EXPECT_LT(back_left.x, -0.2);
  EXPECT_LT(back_left.theta, -0.5);  // reversing with left steering turns clockwise
  // Opposite-phase steering: yaw rate v * tan(delta) / (wheelbase / 2).
  const double expected_rate = 0.5 * std::tan(0.45) / 0.15;
  EXPECT_NEAR(left.theta, expected_rate * 1.5, 0.35 * expected_rate * 1.5);
}

TEST(MujocoPhysics, BallDeceleratesAtTheConfiguredRollingFriction) {
  for (double decel : {0.2, 0.5}) {
    RealSpec real = neutral_real();
    real.ball_deceleration = decel;
    MujocoPhysics p(two_robot_spec(), real);
    WorldState s = state_with({-1.5, 1.2, 0}, {-1.5, -1.2, 0}, -1.0, 0.0);
    s.ball.vx = 1.2;
    p.reset(s, 3);
    const Action stop[2] = {};
    for (int t = 0; t < 5; ++t) p.step(stop);
    const double v0 = p.state().ball.vx;
    for (int t = 0; t < 10; ++t) p.step(stop);
    const double measured = (v0 - p.state().ball.vx) / 1.0;
    EXPECT_NEAR(measured, decel, 0.2 * decel) << "configured " << decel;
  }
}

// Rolling at an angle to the world's axes, the ball keeps its course and
// decelerates as configured. MuJoCo's pyramidal friction cones are not
// isotropic: a ball rolling at 34 degrees curved by 3.4
// degrees in 1.2 s and decelerated at 0.36 instead of 0.5 m/s^2; the
// elliptic cones (the model's <option cone>) hold it within 0.1 degree.
TEST(MujocoPhysics, ABallRollingAtAnAngleKeepsItsCourseAndDeceleration) {
  for (double angle : {0.6, 2.3}) {
    RealSpec real = neutral_real();
    real.ball_deceleration = 0.5;
    MujocoPhysics p(two_robot_spec(), real);
    WorldState s = state_with({-1.5, -1.0, 0}, {-1.5, -0.3, 0}, -0.5, 0.0);
    s.ball.vx = 2.0 * std::cos(angle);
    s.ball.vy = 2.0 * std::sin(angle);
    p.reset(s, 3);
    const Action stop[2] = {};
    p.step(stop);
    const double v0 = std::hypot(p.state().ball.vx, p.state().ball.vy);
    for (int t = 0; t < 8; ++t) {
      p.step(stop);
      EXPECT_NEAR(std::atan2(p.state().ball.vy, p.state().ball.vx), angle, 0.01)
          << "angle " << angle << ", step " << t;
    }
    const double measured = (v0 - std::hypot(p.state().ball.vx, p.state().ball.vy)) / 0.8;
    EXPECT_NEAR(measured, 0.5, 0.05) << "angle " << angle;
  }
}

// The ratio of the ball's speed normal to what it hits after and before
// the bounce, and of its tangential speed: rolling at 1 m/s into the side
// wall at 45 degrees, or straight into a standing robot's side.
struct Bounce {
  double normal = 0, tangential = 0;
};
Bounce bounce_off(const RealSpec& real, bool robot) {
  const WorldSpec spec = two_robot_spec();
  MujocoPhysics p(spec, real);
  const double wall = spec.field.width / 2 - spec.ball.radius;
  WorldState s = robot ? state_with({0.6, 0, M_PI / 2}, {-1.5, -1.2, 0}, -0.2, 0.0)
                       : state_with({-1.5, -1.2, 0}, {1.5, -1.2, 0}, 0.0, wall - 0.4);
  s.ball.vx = 1.0;
  s.ball.vy = robot ? 0.0 : 1.0;
  p.reset(s, 3);
  const Action stop[2] = {};
  // Normal: +y for the wall, +x for the robot.
  auto normal = [&] { return robot ? p.state().ball.vx : p.state().ball.vy; };
  auto tangent = [&] { return robot ? p.state().ball.vy : p.state().ball.vx; };
  double n_in = 0, t_in = 0;
  for (int t = 0; t < 20 && normal() > 0; ++t) {
    n_in = normal();
    t_in = tangent();
    p.step(stop);
  }
  Bounce b;
  b.normal = -normal() / n_in;
  b.tangential = robot ? 0.0 : tangent() / t_in;
  return b;
}

// MuJoCo's soft contacts alone return 0.1-0.25 of the approach speed; the
// bounce gives the configured restitution (by default the simulation's),
// as the simulation's walls and robots do.
TEST(MujocoPhysics, WallsAndRobotsBounceTheBallWithTheConfiguredRestitution) {
  for (double e : {0.2, 0.6}) {
    RealSpec real = neutral_real();
    real.restitution = e;
    for (bool robot : {false, true}) {
      const Bounce b = bounce_off(real, robot);
      // Measured over one control period, in which rolling friction and the
      // rest of the contact take 0.05-0.1 of the approach speed (0.6 gives
      // 0.49-0.50; the simulation's walls 0.56 by the same measure).
      EXPECT_NEAR(b.normal, e, 0.15) << "restitution " << e << (robot ? ", a robot" : ", a wall");
      if (!robot) {
        EXPECT_GT(b.tangential, 0.85);
      }
    }
  }
  const Bounce nominal = bounce_off(neutral_real(), false);  // -1: the simulation's 0.6
  EXPECT_NEAR(nominal.normal, two_robot_spec().ball.restitution, 0.15);
}

// A ball that has rolled a long way has turned many times; its bounce must
// still give the configured restitution and keep its speed along the wall.
// MuJoCo keeps a free joint's spin in the body's own frame: written as world
// values the spin would be wrong after any turn, the ball
// would slip on the floor, and this bounce would keep 0.75 of the speed
// along the wall.
TEST(MujocoPhysics, ABallThatHasRolledFarBouncesAsConfigured) {
  WorldSpec spec = two_robot_spec();
  spec.field.corner_fillet = 0.0;  // square corners: it meets the side wall at x = 1.5, where
                                   // the corner's fillet would begin
  MujocoPhysics p(spec, neutral_real());
  WorldState s = state_with({-1.5, -1.0, 0}, {-1.5, -0.3, 0}, -0.5, 0.0);
  s.ball.vx = 2.0 * std::cos(0.6);
  s.ball.vy = 2.0 * std::sin(0.6);
  p.reset(s, 3);
  const Action stop[2] = {};
  double vx_in = 0, vy_in = 0, rolled = 0, x0 = s.ball.x, y0 = s.ball.y;
  for (int t = 0; t < 30 && p.state().ball.vy > 0; ++t) {
    vx_in = p.state().ball.vx;
    vy_in = p.state().ball.vy;
    rolled = std::hypot(p.state().ball.x - x0, p.state().ball.y - y0);
    p.step(stop);
  }
  ASSERT_LT(p.state().ball.vy, 0) << "the ball never reached the wall";
  EXPECT_GT(rolled, 1.5);  // about 14 turns of the ball's circumference before the bounce
  EXPECT_NEAR(-p.state().ball.vy / vy_in, spec.ball.restitution, 0.1);
  EXPECT_GT(p.state().ball.vx / vx_in, 0.93);
}

TEST(MujocoPhysics, ReportsRobotAndBallContacts) {
  MujocoPhysics p(two_robot_spec(), neutral_real());
  p.reset(state_with({-0.6, 0, 0}, {0.6, 0, M_PI}, 0.0, 1.0), 5);
  bool collided = false;
  const Action both[2] = {{1, 0}, {1, 0}};
  for (int t = 0; t < 30 && !collided; ++t) {
    p.step(both);
    collided = p.state().contacts.robot_robot;
  }
  EXPECT_TRUE(collided);

  p.reset(state_with({-0.6, 0, 0}, {-1.5, 1.2, 0}, 0.0, 0.0), 5);
  int toucher = -1;
  const Action push[2] = {{1, 0}, {0, 0}};
  for (int t = 0; t < 30 && toucher < 0; ++t) {
    p.step(push);
    toucher = p.state().contacts.ball_touched_by;
  }
  EXPECT_EQ(toucher, 0);
  for (int t = 0; t < 10; ++t) p.step(push);
  EXPECT_GT(p.state().ball.x, 0.2);  // pushed forward
}

TEST(MujocoPhysics, FrontBumperKicksTheBall) {
  for (double kick : {0.0, 1.2}) {
    RealSpec real = neutral_real();
    real.kick_speed = kick;
    MujocoPhysics p(two_robot_spec(), real);
    p.reset(state_with({-1.2, 0, 0}, {-1.5, 1.2, 0}, 0.0, 0.0), 5);
    const Action push[2] = {{1, 0}, {0, 0}};
    double fastest = 0;
    for (int t = 0; t < 30; ++t) {
      p.step(push);
      fastest = std::max(fastest, std::hypot(p.state().ball.vx, p.state().ball.vy));
    }
    // As the simulation's bumper: the robot's speed (0.5 m/s), the bounce
    // (restitution 0.6 x the approach speed 0.5) and the kick; measured at
    // the end of a control period, after some rolling friction.
    const double expected = 0.5 + 0.6 * 0.5 + kick;
    EXPECT_LT(fastest, expected + 0.02) << "kick " << kick;
    EXPECT_GT(fastest, expected - 0.15) << "kick " << kick;
  }
}

TEST(MujocoPhysics, LatencyDelaysAndGainScalesTheMotion) {
  RealSpec late = neutral_real();
  late.latency_steps = 3;
  MujocoPhysics p(two_robot_spec(), late);
  p.reset(state_with({0, 0, 0}, {-1.5, 1.2, 0}, -1.5, -1.2), 1);
  const Action go[2] = {{1, 0}, {0, 0}};
  for (int t = 0; t < 3; ++t) p.step(go);
  EXPECT_NEAR(p.state().robots[0].pose.x, 0.0, 0.005);
  p.step(go);
  EXPECT_GT(p.state().robots[0].pose.x, 0.002);  // moving from the 4th step on

  RealSpec slow = neutral_real();
  slow.motor_gain = {0.5, 1.0};
  const double full = drive({1, 0}, 20).x;
  const double half = drive({1, 0}, 20, slow).x;
  EXPECT_NEAR(half / full, 0.5, 0.1);
}

TEST(MujocoPhysics, SteeringOffsetMakesStraightDrivingCurve) {
  RealSpec bent = neutral_real();
  bent.steer_offset = {0.05};
  EXPECT_GT(drive({1, 0}, 20, bent).theta, 0.1);
}

// A MuJoCo robot driving into a wall steeply stops against it (its wheels
// do not slip sideways), where the kinematic robot slides along it
// (KinematicPhysics.ARobotDrivingIntoAWallSlidesAlongIt); at a shallow
// angle it turns along the wall and drives on.
// Robot 0 from (0, 1.0) at heading theta, 30 control periods at full speed.
RobotState drive_at_wall(double theta) {
  MujocoPhysics p(two_robot_spec(), neutral_real());
  p.reset(state_with({0, 1.0, theta}, {-1.5, -1.2, 0}, -1.5, 0.0), 1);
  const Action go[2] = {{1, 0}, {0, 0}};
  for (int t = 0; t < 30; ++t) p.step(go);
  return p.state().robots[0];
}

TEST(MujocoPhysics, ARobotDrivingSteeplyIntoAWallStalls) {
  const RobotState steep = drive_at_wall(1.2);  // 0.37 rad from the wall's normal
  EXPECT_LT(std::abs(steep.speed), 0.05);
  EXPECT_LT(steep.pose.x, 0.3);                   // where it met the wall: 0.09 m; sliding: 0.51 m
  const RobotState shallow = drive_at_wall(0.5);  // 1.07 rad from it
  EXPECT_GT(shallow.speed, 0.4);
  EXPECT_GT(shallow.pose.x, 1.0);  // the kinematic slide: 1.24 m
}

// The stall reflex (RealSpec::stall_steps): robot 0 drives from (x, 1.0)
// into the wall y = +1.5 at heading `theta`, `periods` control periods at
// full speed (the steering as given); its poses after every period.
std::vector<RobotState> drive_into_wall(const RealSpec& real, double theta, int phi, double x = 0.0,
                                        int periods = 40) {
  MujocoPhysics p(two_robot_spec(), real);
  p.reset(state_with({x, 1.0, theta}, {-1.5, -1.2, 0}, -1.5, 0.0), 1);
  const Action go[2] = {{1, phi}, {0, 0}};
  std::vector<RobotState> out;
  for (int t = 0; t < periods; ++t) {
    p.step(go);
    out.push_back(p.state().robots[0]);
  }
  return out;
}

TEST(MujocoPhysics, AStalledRobotBacksOffWithTheReflexAndStaysWithout) {
  RealSpec off = neutral_real();
  RealSpec on = neutral_real();
  on.stall_steps = 5;
  on.backoff_steps = 6;
  on.backoff_turn = false;  // straight back: how far it gets from the wall measures the reflex
  const double head_on = M_PI / 2;  // facing the wall
  const auto pressed = drive_into_wall(off, head_on, 0);
  const auto reflex = drive_into_wall(on, head_on, 0);
  // Both reach the wall (its body's front at y = 1.5) within a second and
  // are the same until the first stalled periods have passed.
  EXPECT_GT(pressed[10].pose.y, 1.2);
  for (int t = 0; t < 10; ++t) EXPECT_EQ(pressed[t].pose.y, reflex[t].pose.y) << t;
  // Without the reflex it stays there; with it, it backs away from the wall
  // (half speed, 0.6 s: some 10-15 cm) and drives into it again.
  EXPECT_GT(pressed.back().pose.y, pressed[10].pose.y - 0.01);
  double lowest = reflex[10].pose.y;
  int backing = 0;
  for (size_t t = 10; t < reflex.size(); ++t) {
    lowest = std::min(lowest, reflex[t].pose.y);
    backing += reflex[t].speed < -0.05 ? 1 : 0;
  }
  EXPECT_LT(lowest, pressed[10].pose.y - 0.06);
  EXPECT_GE(backing, 4);
}

// With backoff_turn the reflex backs off on full lock, turning the robot's
// heading towards the field's centre (here: from facing the wall y = +1.5,
// heading pi/2 at x = 0.5, towards -x, heading up to pi), where the
// mirrored steering of a head-on push backs it off straight.
std::vector<RobotState> turn_off_wall(bool turn) {
  RealSpec real = neutral_real();
  real.stall_steps = 5;
  real.backoff_steps = 10;
  real.backoff_turn = turn;
  return drive_into_wall(real, M_PI / 2, 0, 0.5, 24);
}

TEST(MujocoPhysics, TheTurningReflexTurnsTowardsTheFieldsCentre) {
  const auto straight = turn_off_wall(false);
  const auto turning = turn_off_wall(true);
  double straight_most = 0, turning_most = 0;
  for (size_t t = 0; t < straight.size(); ++t) {
    straight_most = std::max(straight_most, std::abs(straight[t].pose.theta - M_PI / 2));
    turning_most = std::max(turning_most, turning[t].pose.theta - M_PI / 2);
  }
  EXPECT_LT(straight_most, 0.05);  // backs off straight and drives in again
  EXPECT_GT(turning_most, 0.25);   // 10 periods at up to a quarter metre a second on full lock
  EXPECT_GT(turning.back().pose.theta, M_PI / 2 + 0.25);  // and it drives on at that angle
}

TEST(MujocoPhysics, TheStallReflexLeavesAMovingRobotAlone) {
  RealSpec on = neutral_real();
  on.stall_steps = 3;
  MujocoPhysics a(two_robot_spec(), neutral_real()), b(two_robot_spec(), on);
  const WorldState s = state_with({-1.0, 0.0, 0.3}, {1.0, 1.0, 0}, 0.5, 0.5);
  a.reset(s, 4);
  b.reset(s, 4);
  for (int t = 0; t < 25; ++t) {
    const Action act[2] = {{1, t < 12 ? 1 : -1}, {0, 0}};
    a.step(act);
    b.step(act);
    ASSERT_EQ(a.state().robots[0].pose.x, b.state().robots[0].pose.x) << t;
    ASSERT_EQ(a.state().robots[0].pose.y, b.state().robots[0].pose.y) << t;
    ASSERT_EQ(a.state().ball.x, b.state().ball.x) << t;
  }
}

TEST(MujocoMjcf, FovyFollowsTheAspect) {
  EXPECT_NEAR(fovy_degrees(1.2, 160, 120), 2 * std::atan(std::tan(0.6) * 0.75) * 180 / M_PI, 1e-12);
  EXPECT_NEAR(rolling_friction_for(0.35, 0.11) * 5 * 9.81 / 7 / 0.11, 0.35, 1e-12);
}

}  // namespace
}  // namespace cvarl::world
