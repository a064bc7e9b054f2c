// Contacts::robots_at_wall in both physics: a robot pressed against a wall
// is reported in every step it pushes there and in no other; a robot in the
// open, or parked, never is.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/mujoco_physics.h"
#include "cvarl/world/spec_toml.h"
#include "vision/real_fixture.h"

namespace cvarl::world {
namespace {

using testing::state_with;
using testing::two_robot_spec;

// Per control period: robot 0's bit, robot 1's bit. Robot 0 starts at
// (0, 1.0) facing the wall y = +1.5 and drives at it for `push` periods,
// then backs off for `back` periods; robot 1 stays parked in the open.
template <class Physics>
std::vector<std::pair<bool, bool>> at_wall(Physics& p, int push, int back) {
  std::vector<std::pair<bool, bool>> out;
  for (int t = 0; t < push + back; ++t) {
    const Action a[2] = {{t < push ? 1 : -1, 0}, {0, 0}};
    p.step(a);
    const std::uint32_t bits = p.state().contacts.robots_at_wall;
    out.emplace_back((bits & 1u) != 0, (bits & 2u) != 0);
  }
  return out;
}

// The robot's front (0.225 m ahead of its centre) is 0.275 m from the wall:
// at up to 0.5 m/s it gets there in 6-8 periods, and stays while it pushes.
void expect_pressed_then_free(const std::vector<std::pair<bool, bool>>& bits, int push) {
  EXPECT_FALSE(bits[0].first);
  EXPECT_FALSE(bits[1].first);
  for (int t = 12; t < push; ++t) EXPECT_TRUE(bits[static_cast<size_t>(t)].first) << t;
  // Backing off leaves the wall within a few periods.
  for (size_t t = static_cast<size_t>(push) + 4; t < bits.size(); ++t)
    EXPECT_FALSE(bits[t].first) << t;
  for (const auto& b : bits) EXPECT_FALSE(b.second);
}

TEST(WallContact, AKinematicRobotPushingAWallIsReportedThereOnly) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics p(spec);
  p.reset(state_with({0, 1.0, M_PI / 2}, {-1.0, -0.5, 0}, -1.5, -1.0), 0);
  expect_pressed_then_free(at_wall(p, 30, 12), 30);
}

TEST(WallContact, AMujocoRobotPushingAWallIsReportedThereOnly) {
  // No stall reflex: the robot keeps pushing for all 30 periods.
  MujocoPhysics p(two_robot_spec(), testing::neutral_real());
  p.reset(state_with({0, 1.0, M_PI / 2}, {-1.0, -0.5, 0}, -1.5, -1.0), 1);
  expect_pressed_then_free(at_wall(p, 30, 12), 30);
}

TEST(WallContact, ARobotDrivingInTheOpenIsNeverReported) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics k(spec);
  MujocoPhysics m(two_robot_spec(), RealSpec{});
  // Along the field's centre line, 1.5 m of the 4 m, then back.
  k.reset(state_with({-0.8, 0, 0}, {-1.0, -1.0, 0}, -1.5, 1.0), 0);
  m.reset(state_with({-0.8, 0, 0}, {-1.0, -1.0, 0}, -1.5, 1.0), 1);
  for (const auto& b : at_wall(k, 25, 25)) EXPECT_FALSE(b.first || b.second);
  for (const auto& b : at_wall(m, 25, 25)) EXPECT_FALSE(b.first || b.second);
}

}  // namespace
}  // namespace cvarl::world
