// Rendering the robots' cameras of a step on several threads (real.
// render_threads > 1, each lane with its own GL context) gives the same
// frames, byte for byte, and the same features as the sequential loop,
// including the seeded pixel noise, over a MuJoCo run.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "cvarl/vision/rendered_camera.h"
#include "cvarl/world/mujoco_physics.h"
#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

world::RealSpec paper_like_real() {
  world::RealSpec real;
  real.pixel_noise = 4.0;
  real.camera_tilt = {0.35, 0.45, 0.4};
  real.camera_hfov = {1.2, 1.1, 1.15};
  real.camera_roll = {0.0, 0.04, -0.03};
  real.camera_lens_offset = {0.0, 0.03, -0.02};
  real.motor_noise = 0.05;
  return real;
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type() || !a.isContinuous() || !b.isContinuous())
    return false;
  return std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

void expect_same(const world::Observation& a, const world::Observation& b, int step, int robot) {
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (size_t k = 0; k < a.targets.size(); ++k) {
    const world::Features &fa = a.targets[k], &fb = b.targets[k];
    EXPECT_EQ(fa.visible, fb.visible) << "step " << step << " robot " << robot << " target " << k;
    for (int j = 0; j < fa.size(); ++j) {
      EXPECT_EQ(fa.v[static_cast<size_t>(j)], fb.v[static_cast<size_t>(j)])
          << "step " << step << " robot " << robot << " target " << k << " entry " << j;
    }
  }
}

// Runs MuJoCo with random actions and compares a sequential camera with a
// parallel one step by step; returns the number of frames compared.
int compare_run(const world::WorldSpec& spec, const world::RealSpec& real, int threads, int steps) {
  world::RealSpec par = real;
  par.render_threads = threads;
  RenderedCamera seq_cam(spec, real, 11), par_cam(spec, par, 11);
  EXPECT_EQ(seq_cam.lanes(), 1);
  EXPECT_EQ(par_cam.lanes(), threads);
  const size_t n = spec.robots.size();
  world::MujocoPhysics physics(spec, real);
  world::WorldState start = testing::state_with({-1.0, 0.3, 0.2}, {0.8, -0.2, 2.8}, -0.3, 0.0);
  start.robots.resize(n);
  if (n > 2) start.robots[2].pose = {0.2, 0.9, -1.2};
  physics.reset(start, 5);
  std::vector<world::Observation> a(n), b(n);
  for (auto* obs : {&a, &b}) {
    for (auto& o : *obs) o.targets.resize(n + 1);
  }
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> pick(0, world::kNumActions - 1);
  std::vector<world::Action> actions(n);
  int frames = 0;
  for (int t = 0; t < steps; ++t) {
    if (t == steps / 2) {  // an episode boundary: both cameras reseeded alike
      seq_cam.reset(99);
      par_cam.reset(99);
    }
    if (t % 6 == 0) {
      for (auto& u : actions) u = world::kActions[pick(rng)];
    }
    physics.step(actions);
    seq_cam.observe_all(physics.state(), a);
    par_cam.observe_all(physics.state(), b);
    for (size_t r = 0; r < n; ++r) {
      const int robot = static_cast<int>(r);
      EXPECT_TRUE(same_bytes(seq_cam.image_of(robot), par_cam.image_of(robot)))
          << "step " << t << " robot " << r << ": max diff "
          << cv::norm(seq_cam.image_of(robot), par_cam.image_of(robot), cv::NORM_INF);
      expect_same(a[r], b[r], t, robot);
      ++frames;
    }
    EXPECT_TRUE(same_bytes(seq_cam.last_image(), par_cam.last_image()));
    if (::testing::Test::HasFailure()) break;
  }
  return frames;
}

TEST(ParallelRender, TwoRobotsOnTwoThreadsEqualTheSequentialFrames) {
  EXPECT_EQ(compare_run(testing::two_robot_spec(), paper_like_real(), 2, 120), 240);
}

// Three robots on two lanes: robots 0 and 2 on the calling thread, robot 1
// on the worker; the noise seeds still follow robot order.
TEST(ParallelRender, ThreeRobotsOnTwoLanesEqualTheSequentialFrames) {
  world::WorldSpec spec = testing::two_robot_spec();
  world::RobotSpec third = spec.robots[1];
  third.name = "third";
  third.colour = {0.2, 0.2, 0.2};
  spec.robots.push_back(third);
  EXPECT_EQ(compare_run(spec, paper_like_real(), 2, 40), 120);
}

// The raw frames of a worker lane's own GL context equal the calling
// thread's for the same state and camera (no noise).
TEST(ParallelRender, WorkerContextRendersTheSameRawFrame) {
  const world::WorldSpec spec = testing::two_robot_spec();
  world::RealSpec real = paper_like_real();
  real.pixel_noise = 0;
  world::RealSpec par = real;
  par.render_threads = 2;
  RenderedCamera seq_cam(spec, real), par_cam(spec, par);
  const world::WorldState s = testing::state_with({-0.5, 0, 0}, {1.0, 0.6, -2.5}, 0.6, -0.2);
  std::vector<world::Observation> a(2), b(2);
  for (auto* obs : {&a, &b}) {
    for (auto& o : *obs) o.targets.resize(3);
  }
  seq_cam.observe_all(s, a);
  par_cam.observe_all(s, b);
  for (int r = 0; r < 2; ++r) {
    EXPECT_TRUE(same_bytes(seq_cam.image_of(r), par_cam.image_of(r))) << "robot " << r;
    EXPECT_TRUE(same_bytes(par_cam.image_of(r), seq_cam.renderer().render(s, r))) << "robot " << r;
  }
  // Something is in view: the comparison is not of two empty frames.
  EXPECT_TRUE(b[0].targets[0].visible || b[0].targets[2].visible);
}

}  // namespace
}  // namespace cvarl::vision
