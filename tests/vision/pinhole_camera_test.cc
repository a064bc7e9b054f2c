// The analytic pinhole camera: hand-computed projections and features.
#include "cvarl/vision/pinhole_camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cvarl/vision/pinhole_projection.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::vision {
namespace {

using world::Pose;
using world::TargetKind;

// hfov 90 deg, 160 x 120, no tilt: f = 80 px, so a point at lateral offset
// a and depth d lands at u = 80 - 80 a / d (a > 0 to the left).
world::WorldSpec simple_spec() {
  world::WorldSpec s = world::default_world_spec();
  s.camera.hfov = M_PI / 2;
  s.camera.width = 160;
  s.camera.height = 120;
  s.camera.tilt = 0.0;
  s.camera.mount_height = 0.35;
  s.camera.forward = 0.15;
  s.camera.noise_std = 0.0;  // exact projections: the geometry checks compare to 1e-9
  return s;
}

world::WorldState state_with(const world::WorldSpec& spec, Pose observer, Pose other, double bx,
                             double by) {
  world::WorldState s;
  s.robots.resize(spec.robots.size());
  s.robots[0].pose = observer;
  s.robots[1].pose = other;
  s.ball = {bx, by, 0, 0};
  return s;
}

TEST(PinholeProjection, KnownPosesProjectToKnownPixels) {
  const world::WorldSpec s = simple_spec();
  auto p = project_point(s, {0, 0, 0}, 2.15, 0.5, 0.35);  // 2 m ahead, 0.5 m left
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->u, 60.0, 1e-9);
  EXPECT_NEAR(p->v, 60.0, 1e-9);
  EXPECT_NEAR(p->depth, 2.0, 1e-12);
  p = project_point(s, {0, 0, 0}, 1.15, 0.0, 0.10);  // 1 m ahead, 0.25 m below the camera
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->u, 80.0, 1e-9);
  EXPECT_NEAR(p->v, 80.0, 1e-9);
  // Facing +y from (1, 1): the camera is at (1, 1.15); a point 1 m ahead and 0.5 m to the left.
  p = project_point(s, {1, 1, M_PI / 2}, 0.5, 2.15, 0.35);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->u, 40.0, 1e-9);
  EXPECT_NEAR(p->v, 60.0, 1e-9);
  // Tilted camera: a point on the optical axis projects to the image centre.
  world::WorldSpec t = s;
  t.camera.tilt = 0.35;
  p = project_point(t, {0, 0, 0}, 0.15 + 2 * std::cos(0.35), 0.0, 0.35 - 2 * std::sin(0.35));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->u, 80.0, 1e-9);
  EXPECT_NEAR(p->v, 60.0, 1e-9);
  // Behind the camera.
  EXPECT_FALSE(project_point(s, {0, 0, 0}, -1.0, 0.0, 0.35));
}

TEST(PinholeCamera, FeatureVectorsHaveTheDocumentedSizes) {
  const world::WorldSpec s = simple_spec();
  PinholeCamera cam(s);
  world::Observation o;
  cam.observe(state_with(s, {0, 0, 0}, {1, 0.5, 0}, 1, -0.3), 0, o);
  ASSERT_EQ(o.targets.size(), 3u);
  EXPECT_EQ(o.targets[0].kind, TargetKind::Ball);
  EXPECT_EQ(o.targets[0].size(), 4);
  EXPECT_EQ(o.targets[1].kind, TargetKind::Goal);
  EXPECT_EQ(o.targets[1].size(), 11);
  EXPECT_EQ(o.targets[2].kind, TargetKind::Robot);
  EXPECT_EQ(o.targets[2].robot, 1);
  EXPECT_EQ(o.targets[2].size(), 5);
}

TEST(PinholeCamera, BallOnTheOpticalAxis) {
  world::WorldSpec s = simple_spec();
  s.camera.mount_height = s.ball.radius;
  PinholeCamera cam(s);
  world::Observation o;
  cam.observe(state_with(s, {0, 0, 0}, {-1.5, 1.2, 0}, 2.15, 0.0), 0, o);
  const world::Features& b = o.targets[0];
  ASSERT_TRUE(b.visible);
  const double r = s.ball.radius;
  const double rad = 80.0 * r / std::sqrt(4.0 - r * r);
  EXPECT_NEAR(b.v[0], 0.0, 1e-12);
  EXPECT_NEAR(b.v[1], 0.0, 1e-12);
  EXPECT_NEAR(b.v[2], 2 * rad / 160.0, 1e-12);
  EXPECT_NEAR(b.v[3], 2 * rad / 120.0, 1e-12);
}

TEST(PinholeCamera, GoalCornersCentroidAndArea) {
  world::WorldSpec s = simple_spec();
  s.camera.mount_height = 0.5 * s.goal.height;
  PinholeCamera cam(s);
  world::Observation o;
  cam.observe(state_with(s, {0, 0, 0}, {-1.5, 1.2, 0}, -1.0, -1.0), 0, o);
  const world::Features& g = o.targets[1];
  ASSERT_TRUE(g.visible);
  const double d = 2.0 - 0.15;
  const double nx = 0.5 * s.goal.width / d;                       // / tan(45 deg)
  const double ny = 0.5 * s.goal.height / d * (160.0 / 120.0);    // square pixels
  const double expect[8] = {-nx, ny, -nx, -ny, nx, -ny, nx, ny};  // BL TL TR BR
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(g.v[i], expect[i], 1e-9) << i;
  EXPECT_NEAR(g.v[8], 0.0, 1e-9);
  EXPECT_NEAR(g.v[9], 0.0, 1e-9);
  EXPECT_NEAR(g.v[10], (2 * nx * 80) * (2 * ny * 60) / (160.0 * 120.0), 1e-9);
}

TEST(PinholeCamera, ObjectsBehindOrOutsideTheFieldOfViewAreOutOfView) {
  const world::WorldSpec s = simple_spec();
  PinholeCamera cam(s);
  world::Observation o;
  // Facing -x: ball, goal and other robot are all behind.
  cam.observe(state_with(s, {0, 0, M_PI}, {1.0, 0.0, 0}, 1.0, 0.5), 0, o);
  for (const auto& f : o.targets) {
    EXPECT_FALSE(f.visible);
    for (double v : f.v) EXPECT_EQ(v, 0.0);
  }
  // Facing +y: the ball 1 m ahead but 1.5 m to the right is outside 90 deg.
  cam.observe(state_with(s, {0, -1.0, M_PI / 2}, {-1.5, 1.2, 0}, 1.5, 0.15), 0, o);
  EXPECT_FALSE(o.targets[0].visible);
}

TEST(PinholeCamera, ARobotBetweenCameraAndBallOccludesIt) {
  const world::WorldSpec s = simple_spec();
  PinholeCamera cam(s);
  world::Observation o;
  cam.observe(state_with(s, {-1, 0, 0}, {0.2, 1.2, 0}, 1.0, 0.0), 0, o);
  EXPECT_TRUE(o.targets[0].visible);
  cam.observe(state_with(s, {-1, 0, 0}, {0.2, 0.0, 0}, 1.0, 0.0), 0, o);
  EXPECT_FALSE(o.targets[0].visible);
  EXPECT_TRUE(o.targets[2].visible);
}

TEST(PinholeCamera, HeadingCueSignFollowsTheOtherRobotsHeading) {
  const world::WorldSpec s = simple_spec();
  PinholeCamera cam(s);
  world::Observation o;
  cam.observe(state_with(s, {-1, 0, 0}, {0.5, 0, -M_PI / 2}, -1.8, 1.3), 0, o);  // faces right
  ASSERT_TRUE(o.targets[2].visible);
  EXPECT_GT(o.targets[2].v[4], 0.2);
  cam.observe(state_with(s, {-1, 0, 0}, {0.5, 0, M_PI / 2}, -1.8, 1.3), 0, o);  // faces left
  EXPECT_LT(o.targets[2].v[4], -0.2);
  cam.observe(state_with(s, {-1, 0, 0}, {0.5, 0, 0}, -1.8, 1.3), 0, o);  // faces away
  EXPECT_NEAR(o.targets[2].v[4], 0.0, 1e-12);
  // Its box is centred in the image; its width is that of the 0.35 m rear
  // face, 0.5 - 0.225 + 0.85 = 1.125 m from the camera.
  EXPECT_NEAR(o.targets[2].v[0], 0.0, 1e-12);
  EXPECT_NEAR(o.targets[2].v[2], 0.35 / 1.125 * 80 / 160, 1e-9);
}

// The same seed gives the same noise, another seed other noise; noise
// moves the entries of visible targets and hides none of them.
TEST(PinholeCamera, NoiseIsSeeded) {
  world::WorldSpec s = simple_spec();
  const auto st = state_with(s, {-1, 0, 0}, {0.5, 0.6, 0}, 0.5, -0.3);
  world::Observation exact;
  PinholeCamera(s).observe(st, 0, exact);
  s.camera.noise_std = 0.01;
  PinholeCamera a(s), b(s), c(s);
  a.reset(5);
  b.reset(5);
  c.reset(6);
  world::Observation oa, ob, oc;
  int visible = 0, differs = 0;
  for (int k = 0; k < 200; ++k) {
    a.observe(st, 0, oa);
    b.observe(st, 0, ob);
    c.observe(st, 0, oc);
    for (size_t t = 0; t < oa.targets.size(); ++t) {
      ASSERT_EQ(oa.targets[t].visible, exact.targets[t].visible);
      ASSERT_EQ(oc.targets[t].visible, exact.targets[t].visible);
      ASSERT_EQ(oa.targets[t].v, ob.targets[t].v);
      if (!exact.targets[t].visible) continue;
      ++visible;
      differs += oa.targets[t].v != oc.targets[t].v;
      ASSERT_NE(oa.targets[t].v, exact.targets[t].v);
      for (int i = 0; i < exact.targets[t].size(); ++i)
        ASSERT_NEAR(oa.targets[t].v[i], exact.targets[t].v[i], 0.06);  // 6 sigma
    }
  }
  EXPECT_EQ(visible, 600);  // ball, goal and the other robot in every frame
  EXPECT_EQ(differs, visible);
}

TEST(PinholeCamera, SkippedTargetIsOutOfViewAndTheOthersUnchanged) {
  const world::WorldSpec s = simple_spec();
  PinholeCamera all(s), some(s);
  some.skip(0, 1);  // robot 0's goal
  // Robot 0 at the centre facing the goal, the other robot and the ball ahead.
  const auto st = state_with(s, {0, 0, 0}, {1.0, -0.6, 0}, 0.8, 0.3);
  world::Observation oa, os;
  all.observe(st, 0, oa);
  some.observe(st, 0, os);
  ASSERT_TRUE(oa.targets[1].visible);  // the goal is in view without the skip
  EXPECT_FALSE(os.targets[1].visible);
  for (int i = 0; i < os.targets[1].size(); ++i) EXPECT_EQ(os.targets[1].v[i], 0.0);
  for (size_t t : {size_t{0}, size_t{2}}) {
    EXPECT_EQ(os.targets[t].visible, oa.targets[t].visible);
    EXPECT_EQ(os.targets[t].v, oa.targets[t].v);
  }
  // Robot 1's own view is not affected by robot 0's skip.
  all.observe(st, 1, oa);
  some.observe(st, 1, os);
  EXPECT_EQ(os.targets[1].visible, oa.targets[1].visible);
  EXPECT_EQ(os.targets[1].v, oa.targets[1].v);
  EXPECT_THROW(some.skip(2, 0), std::out_of_range);
  EXPECT_THROW(some.skip(0, 3), std::out_of_range);
}

}  // namespace
}  // namespace cvarl::vision
