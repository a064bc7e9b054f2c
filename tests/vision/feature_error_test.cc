// Rendered-and-segmented features against the analytic camera over random
// states of the paper's field: the error distribution that docs/real.md
// reports. Asserts bounds on medians and 90th percentiles (outliers come
// from occlusion and from the border clipping that the two cameras treat
// differently).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cvarl/vision/pinhole_camera.h"
#include "cvarl/vision/rendered_camera.h"
#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

bool inside(double x) { return std::abs(x) < 0.97; }

TEST(FeatureError, RenderedFeaturesTrackTheAnalyticCamera) {
  world::WorldSpec spec = testing::two_robot_spec();
  spec.robots[1].colour = {0.2, 0.2, 0.2};  // as configs/paper.toml
  // The segmentation's own error: the analytic camera without feature
  // noise, the rendered one as [world.camera] says, without the mounts,
  // lights and pixel noise of paper.toml's [real].
  spec.camera.noise_std = 0.0;
  RenderedCamera rendered(spec, testing::neutral_real());
  PinholeCamera pinhole(spec);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> ux(-1.7, 1.7), uy(-1.2, 1.2), ut(-M_PI, M_PI);
  std::vector<double> ball_err, goal_err, robot_err, size_err;
  int agree = 0, total = 0, cue_agree = 0, cue_total = 0;
  world::Observation got, want;
  for (int n = 0; n < 300; ++n) {
    // Observer facing roughly towards the goal half the time.
    const world::Pose r0{ux(rng), uy(rng), n % 2 ? ut(rng) : 0.6 * ut(rng) / M_PI};
    world::Pose r1{ux(rng), uy(rng), ut(rng)};
    if (std::hypot(r1.x - r0.x, r1.y - r0.y) < 0.6) r1.x = -r1.x, r1.y = -r1.y;
    const world::WorldState s = testing::state_with(r0, r1, ux(rng), uy(rng));
    rendered.observe(s, 0, got);
    pinhole.observe(s, 0, want);
    for (int k = 0; k < 3; ++k) {
      ++total;
      agree += got.targets[k].visible == want.targets[k].visible;
    }
    const world::Features &gb = got.targets[0], &wb = want.targets[0];
    if (gb.visible && wb.visible && inside(wb.v[0]) && inside(wb.v[1])) {
      ball_err.push_back(std::hypot((gb.v[0] - wb.v[0]) * 80, (gb.v[1] - wb.v[1]) * 60));
      size_err.push_back(std::abs(gb.v[2] - wb.v[2]) * 160);
    }
    const world::Features &gg = got.targets[1], &wg = want.targets[1];
    if (gg.visible && wg.visible) {
      for (int c = 0; c < 4; ++c) {
        if (!inside(wg.v[2 * c]) || !inside(wg.v[2 * c + 1])) continue;
        goal_err.push_back(
            std::hypot((gg.v[2 * c] - wg.v[2 * c]) * 80, (gg.v[2 * c + 1] - wg.v[2 * c + 1]) * 60));
      }
    }
    const world::Features &gr = got.targets[2], &wr = want.targets[2];
    if (gr.visible && wr.visible && inside(wr.v[0]) && inside(wr.v[1])) {
      robot_err.push_back(std::hypot((gr.v[0] - wr.v[0]) * 80, (gr.v[1] - wr.v[1]) * 60));
      if (std::abs(wr.v[4]) > 0.2) {
        ++cue_total;
        cue_agree += (gr.v[4] > 0) == (wr.v[4] > 0);
      }
    }
  }
  std::printf("visibility agreement %.3f (%d targets)\n", double(agree) / total, total);
  std::printf("ball centre px: median %.2f p90 %.2f (n=%zu); ball width px median %.2f p90 %.2f\n",
              quantile(ball_err, 0.5), quantile(ball_err, 0.9), ball_err.size(),
              quantile(size_err, 0.5), quantile(size_err, 0.9));
  std::printf("goal corner px: median %.2f p90 %.2f (n=%zu)\n", quantile(goal_err, 0.5),
              quantile(goal_err, 0.9), goal_err.size());
  std::printf("robot centre px: median %.2f p90 %.2f (n=%zu); cue sign agreement %.3f (n=%d)\n",
              quantile(robot_err, 0.5), quantile(robot_err, 0.9), robot_err.size(),
              cue_total ? double(cue_agree) / cue_total : 0.0, cue_total);
  EXPECT_GT(double(agree) / total, 0.9);
  ASSERT_GT(ball_err.size(), 20u);
  ASSERT_GT(goal_err.size(), 20u);
  ASSERT_GT(robot_err.size(), 10u);
  EXPECT_LT(quantile(ball_err, 0.5), 1.0);
  EXPECT_LT(quantile(ball_err, 0.9), 2.5);
  EXPECT_LT(quantile(goal_err, 0.5), 1.5);
  EXPECT_LT(quantile(goal_err, 0.9), 3.0);
  EXPECT_LT(quantile(robot_err, 0.5), 2.0);
  EXPECT_GT(cue_total ? double(cue_agree) / cue_total : 1.0, 0.8);
}

}  // namespace
}  // namespace cvarl::vision
