// Contacts::ball_hit_wall and ball_wall_after_touch in both physics: a ball
// rolled into a side wall or a corner fillet is reported in the steps it
// touches it and in no other; a ball rolling in the open never is; a robot's
// kick in the open is a touch with no wall after it.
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

struct BallContacts {
  bool hit = false, after_touch = false;
  int touched_by = -1;
  double x = 0, y = 0;  // the ball at the end of the step
};

// Steps `steps` periods with both robots stopped (robot 0 driving forward
// for the first `drive` periods) from `start` with the ball rolling at
// (vx, vy).
template <class Physics>
std::vector<BallContacts> roll(Physics& p, WorldState start, double vx, double vy, int steps,
                               int drive = 0) {
  start.ball.vx = vx;
  start.ball.vy = vy;
  p.reset(start, 1);
  std::vector<BallContacts> out;
  for (int t = 0; t < steps; ++t) {
    const Action a[2] = {{t < drive ? 1 : 0, 0}, {0, 0}};
    p.step(a);
    const Contacts& c = p.state().contacts;
    out.push_back({c.ball_hit_wall, c.ball_wall_after_touch, c.ball_touched_by, p.state().ball.x,
                   p.state().ball.y});
  }
  return out;
}

// Robots parked in the lower half, out of the ball's way.
WorldState parked(double bx, double by) {
  return state_with({-1.0, -1.0, 0}, {1.0, -1.0, M_PI}, bx, by);
}

// The ball from (0, 1.0) at 1.5 m/s towards the wall y = +1.5: 0.39 m to
// go, about 0.15 m a period: it touches in period 3 or 4, and bounces off.
void expect_wall_then_free(const std::vector<BallContacts>& steps) {
  EXPECT_FALSE(steps[0].hit);
  EXPECT_FALSE(steps[1].hit);
  int hits = 0;
  for (const BallContacts& s : steps) {
    hits += s.hit ? 1 : 0;
    EXPECT_EQ(s.after_touch, s.hit);  // no robot touches it
    EXPECT_EQ(s.touched_by, -1);
  }
  EXPECT_GE(hits, 1);
  EXPECT_LE(hits, 3);
  EXPECT_FALSE(steps.back().hit);  // rolling back into the field
}

TEST(BallWallContact, AKinematicBallBouncingOffASideWallIsReportedThereOnly) {
  KinematicPhysics p(default_world_spec());
  expect_wall_then_free(roll(p, parked(0, 1.0), 0, 1.5, 12));
}

TEST(BallWallContact, AMujocoBallBouncingOffASideWallIsReportedThereOnly) {
  MujocoPhysics p(two_robot_spec(), RealSpec{});
  expect_wall_then_free(roll(p, parked(0, 1.0), 0, 1.5, 12));
}

// Into the corner (-2, +1.5) along the diagonal, with 0.4 m fillets: the
// ball meets the fillet, and neither wall, first.
template <class Physics>
void expect_fillet_reported(Physics& p) {
  const double k = 0.5 * std::sqrt(2.0);
  const std::vector<BallContacts> steps = roll(p, parked(-1.2, 0.7), -1.6 * k, 1.6 * k, 14);
  EXPECT_FALSE(steps[0].hit);
  size_t first = 0;
  while (first < steps.size() && !steps[first].hit) ++first;
  ASSERT_LT(first, steps.size());
  // The fillet's face is 0.28 m from the corner along the diagonal: the ball
  // meets it with its centre 0.28 m from both walls, clear of them (0.11 m).
  EXPECT_GT(steps[first].x, -2.0 + 0.2) << first;
  EXPECT_LT(steps[first].y, 1.5 - 0.2) << first;
}

TEST(BallWallContact, ACornerFilletIsAWallInBothPhysics) {
  WorldSpec spec = default_world_spec();
  spec.field.corner_fillet = 0.4;
  KinematicPhysics k(spec);
  expect_fillet_reported(k);
  WorldSpec real = two_robot_spec();
  real.field.corner_fillet = 0.4;
  MujocoPhysics m(real, RealSpec{});
  expect_fillet_reported(m);
}

TEST(BallWallContact, ABallRollingInTheOpenIsNeverReported) {
  KinematicPhysics k(default_world_spec());
  MujocoPhysics m(two_robot_spec(), RealSpec{});
  for (const BallContacts& s : roll(k, parked(-1.0, 0.5), 1.2, 0, 12)) EXPECT_FALSE(s.hit);
  for (const BallContacts& s : roll(m, parked(-1.0, 0.5), 1.2, 0, 12)) EXPECT_FALSE(s.hit);
}

// Robot 0 at (-1, 0) drives into the ball 0.02 m ahead of its bumper and
// kicks it along the centre line: touches, and no wall.
template <class Physics>
void expect_kick_without_wall(Physics& p) {
  const WorldState s = state_with({-1.0, 0, 0}, {1.0, -1.0, M_PI}, -1.0 + 0.225 + 0.11 + 0.02, 0);
  int touches = 0;
  for (const BallContacts& c : roll(p, s, 0, 0, 10, 4)) {
    if (c.touched_by == 0) ++touches;
    EXPECT_FALSE(c.hit);
    EXPECT_FALSE(c.after_touch);
  }
  EXPECT_GE(touches, 1);
}

TEST(BallWallContact, AKickInTheOpenIsATouchWithNoWallAfterIt) {
  KinematicPhysics k(default_world_spec());
  expect_kick_without_wall(k);
  MujocoPhysics m(two_robot_spec(), RealSpec{});
  expect_kick_without_wall(m);
}

}  // namespace
}  // namespace cvarl::world
