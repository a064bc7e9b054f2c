// The rendered camera against the analytic one on frames of known poses.
// Bounds (docs/real.md): ball box centre within 1.5 px, ball box size within
// 2 px + 20 %; goal corners within 2 px, goal area within 8 %; robot box centre
// within 2 px and size within 3 px; heading cue of the same sign.
#include "cvarl/vision/rendered_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "cvarl/vision/pinhole_camera.h"
#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

using testing::state_with;
using testing::two_robot_spec;
using world::Pose;

constexpr double kHalfW = 80.0, kHalfH = 60.0;  // 160 x 120

// The analytic camera's exact projection is the reference the rendered
// features are compared with: no feature noise.
world::WorldSpec exact_spec() {
  world::WorldSpec spec = two_robot_spec();
  spec.camera.noise_std = 0.0;
  return spec;
}

// Rendered as [world.camera] says, without the mounts, lights and pixel
// noise of paper.toml's [real], so that it renders what the analytic camera
// projects.
using testing::neutral_real;

class RenderedCameraTest : public ::testing::Test {
 protected:
  RenderedCameraTest() : spec_(exact_spec()), rendered_(spec_, neutral_real()), pinhole_(spec_) {}

  void observe_both(const world::WorldState& s, int robot) {
    rendered_.observe(s, robot, seen_);
    pinhole_.observe(s, robot, truth_);
    ASSERT_EQ(seen_.targets.size(), 3u);
    ASSERT_EQ(truth_.targets.size(), 3u);
  }

  world::WorldSpec spec_;
  RenderedCamera rendered_;
  PinholeCamera pinhole_;
  world::Observation seen_, truth_;
};

TEST_F(RenderedCameraTest, BallBoxCentreMatchesTheAnalyticProjection) {
  const double balls[][2] = {{1.0, 0.2}, {0.8, -0.3}, {1.6, 0.5}, {1.8, -0.5}, {0.6, 0.05}};
  for (const auto& b : balls) {
    observe_both(state_with({0, 0, 0}, {-1.5, 1.0, 0}, b[0], b[1]), 0);
    const world::Features& got = seen_.targets[0];
    const world::Features& want = truth_.targets[0];
    ASSERT_TRUE(want.visible) << b[0] << "," << b[1];
    ASSERT_TRUE(got.visible) << b[0] << "," << b[1];
    EXPECT_NEAR(got.v[0] * kHalfW, want.v[0] * kHalfW, 1.5) << "ball at " << b[0] << "," << b[1];
    EXPECT_NEAR(got.v[1] * kHalfH, want.v[1] * kHalfH, 1.5) << "ball at " << b[0] << "," << b[1];
    // The analytic box is a circle of radius f r / sqrt(d^2 - r^2), exact on
    // the axis; off axis the true image is an ellipse stretched away from
    // the centre, so the sizes agree within 2 px + 20 %.
    EXPECT_NEAR(got.v[2] * 160, want.v[2] * 160, 2.0 + 0.2 * want.v[2] * 160);
    EXPECT_NEAR(got.v[3] * 120, want.v[3] * 120, 2.0 + 0.2 * want.v[3] * 120);
  }
}

TEST_F(RenderedCameraTest, GoalCornersMatchTheAnalyticProjection) {
  const Pose poses[] = {{0, 0, 0}, {0.3, 0.4, -0.15}, {-0.5, -0.5, 0.2}};
  for (const Pose& p : poses) {
    observe_both(state_with(p, {-1.5, 1.0, 0}, -1.0, -1.2), 0);
    const world::Features& got = seen_.targets[1];
    const world::Features& want = truth_.targets[1];
    ASSERT_TRUE(want.visible);
    ASSERT_TRUE(got.visible);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(got.v[2 * k] * kHalfW, want.v[2 * k] * kHalfW, 2.0) << "corner " << k;
      EXPECT_NEAR(got.v[2 * k + 1] * kHalfH, want.v[2 * k + 1] * kHalfH, 2.0) << "corner " << k;
    }
    EXPECT_NEAR(got.v[8] * kHalfW, want.v[8] * kHalfW, 1.5);
    EXPECT_NEAR(got.v[9] * kHalfH, want.v[9] * kHalfH, 1.5);
    EXPECT_NEAR(got.v[10], want.v[10], 0.08 * want.v[10]);
  }
}

TEST_F(RenderedCameraTest, OtherRobotBoxAndHeadingCueMatch) {
  // The shooter 1.5 m ahead, facing left (+y) then right (-y) of the view.
  for (double heading : {M_PI / 2 - 0.3, -M_PI / 2 + 0.3}) {
    observe_both(state_with({-0.5, 0, 0}, {1.0, 0.1, heading}, -1.5, -1.2), 0);
    const world::Features& got = seen_.targets[2];
    const world::Features& want = truth_.targets[2];
    ASSERT_TRUE(want.visible);
    ASSERT_TRUE(got.visible);
    EXPECT_EQ(got.robot, 1);
    EXPECT_NEAR(got.v[0] * kHalfW, want.v[0] * kHalfW, 2.0);
    EXPECT_NEAR(got.v[1] * kHalfH, want.v[1] * kHalfH, 2.0);
    EXPECT_NEAR(got.v[2] * 160, want.v[2] * 160, 3.0);
    EXPECT_NEAR(got.v[3] * 120, want.v[3] * 120, 3.0);
    // Facing left in the image (+y is to the camera's left) gives a negative cue.
    EXPECT_EQ(std::signbit(got.v[4]), std::signbit(want.v[4]))
        << "cue " << got.v[4] << " vs " << want.v[4];
  }
}

TEST_F(RenderedCameraTest, TargetsBehindTheCameraAreOutOfView) {
  // Robot 0 looks along +x from x = 0; ball and robot 1 are behind it, and
  // it faces away from the goal.
  const world::WorldState s = state_with({0.5, 0, M_PI}, {1.5, 0.2, 0}, 1.2, -0.3);
  rendered_.observe(s, 0, seen_);
  ASSERT_EQ(seen_.targets.size(), 3u);
  for (const world::Features& f : seen_.targets) {
    EXPECT_FALSE(f.visible);
    for (double x : f.v) EXPECT_EQ(x, 0.0);
  }
}

TEST_F(RenderedCameraTest, ObserverDoesNotSeeItself) {
  // Robot 1 sits right in front of robot 0's camera but is the observer.
  const world::WorldState s = state_with({0.4, 0, 0}, {0, 0, 0}, -1.8, 1.3);
  rendered_.observe(s, 1, seen_);
  EXPECT_EQ(seen_.targets[2].robot, 0);
  EXPECT_TRUE(seen_.targets[2].visible);  // robot 0 ahead of robot 1
  rendered_.observe(state_with({-1.0, 1.0, M_PI}, {0, 0, 0}, -1.8, 1.3), 1, seen_);
  EXPECT_FALSE(seen_.targets[2].visible);  // robot 0 behind; robot 1 never sees itself
}

TEST(RenderedCameraGrey, DarkGreyRobotBodyIsFound) {
  world::WorldSpec spec = exact_spec();
  spec.robots[1].colour = {0.2, 0.2, 0.2};  // configs/paper.toml's shooter
  RenderedCamera rendered(spec, neutral_real());
  PinholeCamera pinhole(spec);
  world::Observation got, want;
  const world::WorldState s = state_with({-0.5, 0, 0}, {1.0, 0.1, M_PI / 2 - 0.3}, -1.5, -1.2);
  rendered.observe(s, 0, got);
  pinhole.observe(s, 0, want);
  ASSERT_TRUE(got.targets[2].visible);
  EXPECT_NEAR(got.targets[2].v[0] * kHalfW, want.targets[2].v[0] * kHalfW, 2.0);
  EXPECT_NEAR(got.targets[2].v[2] * 160, want.targets[2].v[2] * 160, 3.0);
  EXPECT_NEAR(got.targets[2].v[3] * 120, want.targets[2].v[3] * 120, 3.0);
  // Looking at the goal with no robot in view: no grey pixels mistaken for one.
  rendered.observe(state_with({0, 0, 0}, {-1.5, 1.0, 0}, 1.0, 0.2), 0, got);
  EXPECT_FALSE(got.targets[2].visible);
}

TEST(RenderedCameraLighting, DimAndBrightScenesGiveTheSameFeatures) {
  const world::WorldSpec spec = two_robot_spec();
  const world::WorldState s = state_with({-0.5, 0, 0}, {1.0, 0.5, 2.0}, 0.6, -0.2);
  const world::RealSpec nominal = neutral_real();  // nominal lights, no pixel noise
  RenderedCamera reference(spec, nominal);
  world::Observation want;
  reference.observe(s, 0, want);
  for (const auto& [head, amb, top] : {std::tuple{0.5, 0.6, 0.5}, std::tuple{1.3, 1.4, 1.3}}) {
    world::RealSpec lit = nominal;
    lit.headlight = head;
    lit.ambient = amb;
    lit.top_light = top;
    RenderedCamera camera(spec, lit);
    world::Observation got;
    camera.observe(s, 0, got);
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(want.targets[k].visible);
      ASSERT_TRUE(got.targets[k].visible) << "target " << k << " light " << head;
      EXPECT_NEAR(got.targets[k].v[0] * kHalfW, want.targets[k].v[0] * kHalfW, 1.0);
      EXPECT_NEAR(got.targets[k].v[1] * kHalfH, want.targets[k].v[1] * kHalfH, 1.0);
    }
  }
}

TEST(RenderedCameraNoise, PixelNoiseIsSeededAndBounded) {
  world::WorldSpec spec = exact_spec();
  world::RealSpec real = neutral_real();
  real.pixel_noise = 12.0;
  RenderedCamera a(spec, real, 7), b(spec, real, 7);
  const world::WorldState s = state_with({0, 0, 0}, {-1.5, 1.0, 0}, 1.0, 0.2);
  world::Observation oa, ob;
  a.observe(s, 0, oa);
  b.observe(s, 0, ob);
  EXPECT_EQ(cv::norm(a.last_image(), b.last_image(), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.last_image(), a.renderer().render(s, 0), cv::NORM_INF), 10.0);
  ASSERT_TRUE(oa.targets[0].visible);
  PinholeCamera pinhole(spec);
  world::Observation truth;
  pinhole.observe(s, 0, truth);
  EXPECT_NEAR(oa.targets[0].v[0] * kHalfW, truth.targets[0].v[0] * kHalfW, 2.0);
  EXPECT_NEAR(oa.targets[0].v[1] * kHalfH, truth.targets[0].v[1] * kHalfH, 2.0);
}

}  // namespace
}  // namespace cvarl::vision
