// The experiment's simulation env (experiment/sim_env.h): its camera skips
// exactly the targets no state source reads (the passer's goal), and the
// rest of every observation is what the full camera gives.
#include "cvarl/experiment/sim_env.h"

#include <gtest/gtest.h>

#include <vector>

#include "cvarl/env/random_policy.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::experiment {
namespace {

TEST(SimEnv, SkipsOnlyThePassersGoal) {
  world::WorldSpec spec = world::default_world_spec();
  spec.camera.noise_std = 0.0;  // noise draws would differ once a target is skipped
  int passer = -1, shooter = -1;
  for (size_t r = 0; r < spec.robots.size(); ++r) {
    (spec.robots[r].role == world::Role::Shooter ? shooter : passer) = static_cast<int>(r);
  }
  ASSERT_GE(passer, 0);
  ASSERT_GE(shooter, 0);
  auto skipping = make_sim_env(spec);
  env::Env full = env::make_simulation_env(spec);
  env::RandomHoldPolicy policy(full.num_robots(), 3);
  std::vector<world::Action> act(static_cast<size_t>(full.num_robots()));
  int passer_goal_seen = 0, shooter_goal_seen = 0, checked = 0;
  for (std::uint64_t episode = 1; episode <= 20; ++episode) {
    const env::StepResult* a = &skipping->reset(episode);
    const env::StepResult* b = &full.reset(episode);
    for (int k = 0; k < 60; ++k) {
      for (size_t r = 0; r < a->obs.size(); ++r) {
        for (size_t t = 0; t < a->obs[r].targets.size(); ++t) {
          const world::Features& fa = a->obs[r].targets[t];
          const world::Features& fb = b->obs[r].targets[t];
          if (static_cast<int>(r) == passer && t == 1) {
            ASSERT_FALSE(fa.visible);
            passer_goal_seen += fb.visible ? 1 : 0;
          } else {
            ASSERT_EQ(fa.visible, fb.visible);
            ASSERT_EQ(fa.v, fb.v);
            ++checked;
          }
        }
      }
      shooter_goal_seen += b->obs[static_cast<size_t>(shooter)].targets[1].visible ? 1 : 0;
      if (a->terminated || a->truncated) break;
      policy.act(act);
      a = &skipping->step(act);
      b = &full.step(act);
    }
  }
  // The full camera does see the passer's goal, so the skip is doing something.
  EXPECT_GT(passer_goal_seen, 0);
  EXPECT_GT(shooter_goal_seen, 0);
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace cvarl::experiment
