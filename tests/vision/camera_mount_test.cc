// Each real robot's camera as mounted ([real] camera_tilt, camera_height,
// camera_hfov, camera_roll, camera_lens_offset): the rendered ball lands on
// the pixel a pinhole camera with that robot's mount predicts, so the MJCF
// camera and the renderer's frustum carry every value (docs/real.md).
#include <gtest/gtest.h>

#include <cmath>

#include "cvarl/vision/pinhole_projection.h"
#include "cvarl/vision/rendered_camera.h"
#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

using testing::state_with;
using testing::two_robot_spec;

constexpr double kW = 160, kH = 120;

// The mounts alone: no pixel noise or lighting change blurs the ball.
world::RealSpec mounted_real() {
  world::RealSpec real = testing::neutral_real();
  real.camera_tilt = {0.35, 0.45};
  real.camera_height = {0.35, 0.38};
  real.camera_hfov = {1.2, 1.1};
  real.camera_roll = {0.0, 0.06};
  real.camera_lens_offset = {0.0, 0.03};
  return real;
}

// Where the ball's centre appears in `robot`'s mounted camera, px: the
// analytic camera with the mount's tilt, height and hfov, then the roll about
// the optical axis (right side up) and the principal point shifted by the
// lens offset.
struct Px {
  double u, v;
};
Px expected_ball_px(const world::WorldSpec& spec, const world::RealSpec& real, int robot,
                    const world::Pose& pose, double bx, double by) {
  const world::MountedCamera m = real.camera(spec.camera, robot);
  world::CameraSpec c = spec.camera;
  c.tilt = m.tilt;
  c.mount_height = m.mount_height;
  c.hfov = m.hfov;
  c.width = static_cast<int>(kW);
  c.height = static_cast<int>(kH);
  const CameraFrame f = camera_frame(c, pose);
  const CameraPoint p = f.to_camera(bx, by, spec.ball.radius);
  const double cr = std::cos(m.roll), sr = std::sin(m.roll);
  const double x = cr * p.x - sr * p.y, y = sr * p.x + cr * p.y;
  return {kW / 2 + f.focal_px * x / p.z + m.lens_offset * kW, kH / 2 + f.focal_px * y / p.z};
}

TEST(CameraMount, RenderedBallFollowsEachRobotsOwnMount) {
  const world::WorldSpec spec = two_robot_spec();
  const world::RealSpec real = mounted_real();
  RenderedCamera camera(spec, real);
  const world::Pose observer{0, 0, 0}, away{-1.6, 1.1, 0};
  const double balls[][2] = {{1.0, 0.2}, {0.8, -0.3}, {1.6, 0.5}, {1.8, -0.5}, {0.7, 0.05}};
  world::Observation out;
  for (int robot = 0; robot < 2; ++robot) {
    for (const auto& b : balls) {
      SCOPED_TRACE("robot " + std::to_string(robot) + " ball " + std::to_string(b[0]) + "," +
                   std::to_string(b[1]));
      const world::WorldState s = robot == 0 ? state_with(observer, away, b[0], b[1])
                                             : state_with(away, observer, b[0], b[1]);
      camera.observe(s, robot, out);
      const world::Features& ball = out.targets[0];
      ASSERT_TRUE(ball.visible);
      const Px want = expected_ball_px(spec, real, robot, observer, b[0], b[1]);
      EXPECT_NEAR((ball.v[0] + 1) * kW / 2, want.u, 1.5);
      EXPECT_NEAR((ball.v[1] + 1) * kH / 2, want.v, 1.5);
    }
  }
}

// Each mount value moves the image the way its definition says: against
// the nominal camera a larger tilt moves the ball up, a positive lens offset
// moves it right by offset x width, a narrower hfov moves it away from the
// centre, a greater height moves it down.
TEST(CameraMount, EachValueMovesTheBallItsOwnWay) {
  const world::WorldSpec spec = two_robot_spec();
  const world::WorldState s = state_with({0, 0, 0}, {-1.6, 1.1, 0}, 1.2, 0.3);
  auto ball_px = [&](const world::RealSpec& real) {
    RenderedCamera camera(spec, real);
    world::Observation out;
    camera.observe(s, 0, out);
    EXPECT_TRUE(out.targets[0].visible);
    return Px{(out.targets[0].v[0] + 1) * kW / 2, (out.targets[0].v[1] + 1) * kH / 2};
  };
  // Each camera value alone, against the camera as [world.camera] says.
  const Px nominal = ball_px(testing::neutral_real());
  world::RealSpec r = testing::neutral_real();
  r.camera_tilt = {0.45};
  EXPECT_LT(ball_px(r).v, nominal.v - 5);
  r = testing::neutral_real();
  r.camera_lens_offset = {0.03};
  const Px shifted = ball_px(r);
  EXPECT_NEAR(shifted.u - nominal.u, 0.03 * kW, 0.5);
  EXPECT_NEAR(shifted.v, nominal.v, 0.5);
  r = testing::neutral_real();
  r.camera_hfov = {1.0};
  EXPECT_GT(std::abs(ball_px(r).u - kW / 2), std::abs(nominal.u - kW / 2) + 2);
  r = testing::neutral_real();
  r.camera_height = {0.42};
  EXPECT_GT(ball_px(r).v, nominal.v + 1);
}

}  // namespace
}  // namespace cvarl::vision
