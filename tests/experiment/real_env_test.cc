// make_real_env (experiment/transfer.h) with [real] physics / camera: each
// switch puts back exactly the simulation's part, so an ablation of the
// gap measures what it says it measures.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "cvarl/experiment/sim_env.h"
#include "cvarl/experiment/transfer.h"
#include "cvarl/vision/pinhole_camera.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

// paper.toml with the [real] physics and camera; `real_ball` false puts the
// ball's [real] keys (deceleration, kick, bounce) back to the simulation's.
ExperimentConfig config_with(const char* physics, const char* camera, double noise,
                             bool real_ball = false) {
  toml::table root = testing::paper_table();
  toml::table& real = *root["real"].as_table();
  real.insert_or_assign("physics", physics);
  real.insert_or_assign("camera", camera);
  if (!real_ball) {
    real.insert_or_assign("ball_deceleration", -1.0);
    real.insert_or_assign("kick_speed", -1.0);
    real.insert_or_assign("restitution", -1.0);
  }
  root["world"]["camera"].as_table()->insert_or_assign("noise_std", noise);
  return experiment_config_from_toml(root, "gap.toml");
}

bool same_observations(const std::vector<world::Observation>& a,
                       const std::vector<world::Observation>& b) {
  if (a.size() != b.size()) return false;
  for (size_t r = 0; r < a.size(); ++r) {
    if (a[r].targets.size() != b[r].targets.size()) return false;
    for (size_t t = 0; t < a[r].targets.size(); ++t) {
      if (a[r].targets[t].visible != b[r].targets[t].visible ||
          a[r].targets[t].v != b[r].targets[t].v)
        return false;
    }
  }
  return true;
}

bool same_state(const world::WorldState& a, const world::WorldState& b) {
  if (a.ball.x != b.ball.x || a.ball.y != b.ball.y) return false;
  for (size_t r = 0; r < a.robots.size(); ++r) {
    const auto &p = a.robots[r].pose, &q = b.robots[r].pose;
    if (p.x != q.x || p.y != q.y || p.theta != q.theta) return false;
  }
  return true;
}

// Steps both environments with the same random actions from the same reset;
// counts the steps (of `steps`, after the reset) whose states / observations
// are identical.
struct Agreement {
  int states = 0, observations = 0, steps = 0;
};
Agreement agreement(env::Env& a, env::Env& b, std::uint64_t seed, int steps) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, world::kNumActions - 1);
  Agreement n;
  a.reset(seed);
  b.reset(seed);
  std::vector<world::Action> act(a.num_robots());
  for (int k = 0; k < steps; ++k) {
    for (auto& x : act) x = world::kActions[static_cast<size_t>(pick(rng))];
    const auto& ra = a.step(act);
    const auto& rb = b.step(act);
    n.states += same_state(a.state(), b.state());
    n.observations += same_observations(ra.obs, rb.obs);
    ++n.steps;
    if (ra.terminated || ra.truncated || rb.terminated || rb.truncated) break;
  }
  return n;
}

TEST(RealEnv, KinematicPhysicsAndTheAnalyticCameraAreTheSimulation) {
  // With the camera's noise on: the analytic camera is seeded as the
  // simulation's is, so even the noise is the same.
  const ExperimentConfig cfg = config_with("kinematic", "analytic", 0.01);
  auto real = make_real_env(cfg, 5);
  auto sim = make_sim_env(cfg.world);
  int steps = 0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const Agreement n = agreement(*real, *sim, seed, 120);
    EXPECT_EQ(n.states, n.steps) << "seed " << seed;
    EXPECT_EQ(n.observations, n.steps) << "seed " << seed;
    steps += n.steps;
  }
  EXPECT_GT(steps, 100);
  // paper.toml's real ball (deceleration 0.5, kick 1.2) reaches the
  // kinematic physics: the trials part.
  const ExperimentConfig ball = config_with("kinematic", "analytic", 0.01, true);
  auto real_ball = make_real_env(ball, 5);
  int same = 0, total = 0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const Agreement n = agreement(*real_ball, *sim, seed, 120);
    same += n.states;
    total += n.steps;
  }
  EXPECT_LT(same, total);
}

TEST(RealEnv, MujocoPhysicsWithTheAnalyticCameraProjectsTheMujocoState) {
  const ExperimentConfig cfg = config_with("mujoco", "analytic", 0.0);
  auto real = make_real_env(cfg, 5);
  auto sim = make_sim_env(cfg.world);
  const Agreement n = agreement(*real, *sim, 4, 60);
  EXPECT_LT(n.states, n.steps / 2);  // MuJoCo's dynamics, not the kinematic ones
  // The observations are the pinhole projection of MuJoCo's state.
  vision::PinholeCamera camera(cfg.world);
  std::vector<world::Action> act(real->num_robots(), world::kActions[1]);
  real->reset(9);
  for (int k = 0; k < 15; ++k) {
    const auto& r = real->step(act);
    std::vector<world::Observation> expected(r.obs.size());
    for (int i = 0; i < real->num_robots(); ++i) camera.observe(real->state(), i, expected[i]);
    EXPECT_TRUE(same_observations(r.obs, expected)) << "step " << k;
  }
}

TEST(RealEnv, KinematicPhysicsWithTheRenderedCameraKeepsTheSimulationsStates) {
  const ExperimentConfig cfg = config_with("kinematic", "rendered", 0.0);
  auto real = make_real_env(cfg, 5);
  auto sim = make_sim_env(cfg.world);
  const Agreement n = agreement(*real, *sim, 4, 40);
  EXPECT_EQ(n.states, n.steps);
  EXPECT_LT(n.observations, n.steps);  // rendered and segmented, not projected
}

}  // namespace
}  // namespace cvarl::experiment
