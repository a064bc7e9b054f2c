// MuJoCo physics seen by both cameras: a random-action run stays physical
// (inside the walls, finite) and the rendered camera agrees with the
// analytic one on what is in view.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cvarl/vision/pinhole_camera.h"
#include "cvarl/vision/rendered_camera.h"
#include "cvarl/world/mujoco_physics.h"
#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

TEST(MujocoWithCameras, RandomRunStaysInsideTheFieldAndCamerasAgree) {
  const world::WorldSpec spec = testing::two_robot_spec();
  world::RealSpec real;
  real.motor_noise = 0.05;
  real.latency_steps = 1;
  world::MujocoPhysics physics(spec, real);
  RenderedCamera rendered(spec, real);
  PinholeCamera pinhole(spec);
  physics.reset(testing::state_with({-1.0, 0.3, 0.2}, {0.8, -0.2, 2.8}, -0.3, 0.0), 9);
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> pick(0, world::kNumActions - 1);
  world::Action actions[2];
  int agree = 0, total = 0;
  world::Observation got, want;
  const double hx = spec.field.length / 2 + spec.goal.depth, hy = spec.field.width / 2;
  for (int t = 0; t < 1500; ++t) {
    if (t % 8 == 0)
      actions[0] = world::kActions[pick(rng)], actions[1] = world::kActions[pick(rng)];
    physics.step(actions);
    const world::WorldState& s = physics.state();
    for (const world::RobotState& r : s.robots) {
      ASSERT_TRUE(std::isfinite(r.pose.x) && std::isfinite(r.pose.y) &&
                  std::isfinite(r.pose.theta));
      ASSERT_LT(std::abs(r.pose.x), hx) << "step " << t;
      ASSERT_LT(std::abs(r.pose.y), hy) << "step " << t;
    }
    ASSERT_LT(std::abs(s.ball.x), hx + 0.05) << "step " << t;
    ASSERT_LT(std::abs(s.ball.y), hy) << "step " << t;
    if (t % 10 != 0) continue;
    for (int robot = 0; robot < 2; ++robot) {
      rendered.observe(s, robot, got);
      pinhole.observe(s, robot, want);
      for (int k = 0; k < 3; ++k) {
        ++total;
        agree += got.targets[k].visible == want.targets[k].visible;
      }
    }
  }
  EXPECT_GT(static_cast<double>(agree) / total, 0.85) << agree << " of " << total;
}

}  // namespace
}  // namespace cvarl::vision
