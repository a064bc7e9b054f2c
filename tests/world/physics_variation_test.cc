// [world.variation]: the kinematic physics varied from trial to trial, each
// trial's values drawn from its seed within the configured ranges, and the
// spec's physics exactly when not varied.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <vector>

#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::world {
namespace {

WorldState open_field(const WorldSpec& spec) {
  WorldState s;
  s.robots.resize(spec.robots.size());
  s.robots[0].pose = {-1.0, 0.8, 0.0};
  s.robots[1].pose = {-1.0, -0.8, 0.0};
  s.ball = {0.0, 0.0, 0.0, 0.0};
  return s;
}

// The ball's rolling deceleration in one trial: a ball rolling freely from
// rest at 1 m/s loses speed at the trial's deceleration.
double measured_deceleration(KinematicPhysics& physics, const WorldSpec& spec, std::uint64_t seed) {
  WorldState s = open_field(spec);
  s.ball = {-0.5, 0.0, 1.0, 0.0};
  physics.reset(s, seed);
  const std::vector<Action> stop(spec.robots.size());
  physics.step(stop);
  return (1.0 - physics.state().ball.vx) / spec.control_period;
}

// Robot 0's speed after driving forward long enough to reach its target.
double cruising_speed(KinematicPhysics& physics, const WorldSpec& spec, std::uint64_t seed) {
  physics.reset(open_field(spec), seed);
  const std::vector<Action> forward = {{1, 0}, {0, 0}};
  for (int k = 0; k < 10; ++k) physics.step(forward);
  return physics.state().robots[0].speed;
}

TEST(PhysicsVariation, OffOrUnsetIsTheSpecsPhysicsExactly) {
  WorldSpec plain = default_world_spec();
  WorldSpec with = plain;
  with.variation.deceleration = 0.5;
  with.variation.motor_gain = 0.2;
  with.variation.latency_steps = 2;
  KinematicPhysics a(plain), b(with), c(plain);
  c.set_varied(true);  // nothing to vary: any() is false
  b.set_varied(true);
  b.set_varied(false);
  const std::vector<Action> act = {{1, 1}, {-1, -1}};
  for (std::uint64_t seed : {1u, 2u}) {
    a.reset(open_field(plain), seed);
    b.reset(open_field(with), seed);
    c.reset(open_field(plain), seed);
    for (int k = 0; k < 30; ++k) {
      a.step(act);
      b.step(act);
      c.step(act);
      for (size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(a.state().robots[i].pose.x, b.state().robots[i].pose.x);
        EXPECT_EQ(a.state().robots[i].pose.theta, b.state().robots[i].pose.theta);
        EXPECT_EQ(a.state().robots[i].pose.x, c.state().robots[i].pose.x);
      }
    }
  }
}

TEST(PhysicsVariation, BallDecelerationIsDrawnPerTrialWithinItsRange) {
  WorldSpec spec = default_world_spec();
  spec.variation.deceleration = 0.4;
  KinematicPhysics physics(spec);
  physics.set_varied(true);
  const double nominal = spec.ball.deceleration;
  std::set<double> seen;
  double lo = 1e9, hi = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const double d = measured_deceleration(physics, spec, seed);
    EXPECT_GE(d, nominal * 0.6 - 1e-9) << seed;
    EXPECT_LE(d, nominal * 1.4 + 1e-9) << seed;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    seen.insert(d);
  }
  // 200 uniform draws cover the range: the extremes lie within 5 % of its ends.
  EXPECT_LT(lo, nominal * (0.6 + 0.04));
  EXPECT_GT(hi, nominal * (1.4 - 0.04));
  EXPECT_GT(seen.size(), 190u);
  // The same seed draws the same trial; switching off restores the nominal.
  EXPECT_EQ(measured_deceleration(physics, spec, 7), measured_deceleration(physics, spec, 7));
  physics.set_varied(false);
  EXPECT_NEAR(measured_deceleration(physics, spec, 7), nominal, 1e-9);
}

TEST(PhysicsVariation, MotorGainScalesTheRobotsTopSpeed) {
  WorldSpec spec = default_world_spec();
  spec.variation.motor_gain = 0.1;
  KinematicPhysics physics(spec);
  physics.set_varied(true);
  const double top = spec.robots[0].top_speed;
  std::set<double> seen;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const double v = cruising_speed(physics, spec, seed);
    EXPECT_GE(v, 0.9 * top - 1e-12);
    EXPECT_LE(v, 1.1 * top + 1e-12);
    seen.insert(v);
  }
  EXPECT_GT(seen.size(), 45u);
  physics.set_varied(false);
  EXPECT_DOUBLE_EQ(cruising_speed(physics, spec, 3), top);
}

TEST(PhysicsVariation, SteeringOffsetTurnsARobotDrivingStraight) {
  WorldSpec spec = default_world_spec();
  spec.variation.steer_offset = 0.05;
  KinematicPhysics physics(spec);
  physics.set_varied(true);
  int left = 0, right = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    physics.reset(open_field(spec), seed);
    const std::vector<Action> forward = {{1, 0}, {0, 0}};
    for (int k = 0; k < 10; ++k) physics.step(forward);
    const RobotState& r = physics.state().robots[0];
    EXPECT_LE(std::abs(r.steer), 0.05 + 1e-12);
    EXPECT_NE(r.pose.theta, 0.0);
    (r.pose.theta > 0 ? left : right) += 1;
  }
  EXPECT_GT(left, 5);
  EXPECT_GT(right, 5);
}

TEST(PhysicsVariation, LatencyDelaysEveryCommandByWholeControlPeriods) {
  WorldSpec spec = default_world_spec();
  spec.variation.latency_steps = 2;
  KinematicPhysics nominal(spec), varied(spec);
  varied.set_varied(true);
  // A command sequence that changes every step, so a delay shows.
  std::vector<std::vector<Action>> commands;
  for (int k = 0; k < 12; ++k)
    commands.push_back({{k % 3 == 2 ? -1 : 1, (k % 2) ? 1 : -1}, {0, 0}});
  std::set<int> delays;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    // The reference: the nominal physics fed `stop` for d steps first.
    varied.reset(open_field(spec), seed);
    std::vector<Pose> path;
    for (const auto& c : commands) {
      varied.step(c);
      path.push_back(varied.state().robots[0].pose);
    }
    int found = -1;
    for (int d = 0; d <= 2 && found < 0; ++d) {
      nominal.reset(open_field(spec), seed);
      bool same = true;
      for (size_t k = 0; k < commands.size(); ++k) {
        const std::vector<Action> stop(2);
        nominal.step(static_cast<int>(k) < d ? stop : commands[k - static_cast<size_t>(d)]);
        same = same && nominal.state().robots[0].pose.x == path[k].x &&
               nominal.state().robots[0].pose.theta == path[k].theta;
      }
      if (same) found = d;
    }
    EXPECT_GE(found, 0) << "seed " << seed << ": no whole-step delay reproduces the path";
    delays.insert(found);
  }
  EXPECT_EQ(delays, (std::set<int>{0, 1, 2}));
}

TEST(PhysicsVariation, KickAndBounceStayInTheirRanges) {
  WorldSpec spec = default_world_spec();
  spec.variation.kick_speed = 0.3;
  spec.variation.restitution = 0.9;
  KinematicPhysics physics(spec);
  physics.set_varied(true);
  double max_bounce = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    // A ball rolling into the side wall at 1 m/s.
    WorldState s = open_field(spec);
    s.ball = {0.0, 0.5 * spec.field.width - spec.ball.radius - 0.02, 0.0, 1.0};
    physics.reset(s, seed);
    const std::vector<Action> stop(2);
    physics.step(stop);
    const double out = -physics.state().ball.vy;
    EXPECT_GE(out, 0.0);
    EXPECT_LE(out, 1.0);  // restitution clamped to at most 1
    max_bounce = std::max(max_bounce, out);
  }
  EXPECT_GT(max_bounce, spec.ball.restitution * 1.2);
}

// configs/paper.toml carries the measured setting commented out: it must
// still parse once uncommented (the lines from "# [world.variation]" to the
// next blank line, without their leading "# ").
TEST(PhysicsVariation, PaperTomlsCommentedSettingParsesWhenUncommented) {
  std::ifstream in(std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml");
  ASSERT_TRUE(in) << "configs/paper.toml";
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line == "# [world.variation]") inside = true;
    if (!inside) continue;
    if (line.empty()) break;
    ASSERT_EQ(line.rfind("# ", 0), 0u) << line;
    block += line.substr(2) + "\n";
  }
  ASSERT_FALSE(block.empty()) << "no commented [world.variation] table in paper.toml";
  const WorldSpec s = world_spec_from_toml(
      toml::parse(std::string_view(block), std::string_view("paper.toml")), "paper.toml");
  EXPECT_TRUE(s.variation.any());
  EXPECT_DOUBLE_EQ(s.variation.deceleration, 0.5);
  EXPECT_EQ(s.variation.latency_steps, 1);
  EXPECT_FALSE(s.variation.validation);
}

}  // namespace
}  // namespace cvarl::world
