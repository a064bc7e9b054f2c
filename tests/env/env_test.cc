// The composed simulation environment: determinism, observation layout,
// trial ends.
#include "cvarl/env/env.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/env/feature_columns.h"
#include "cvarl/env/random_policy.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/world/corner_fillets.h"
#include "cvarl/world/spec_toml.h"
#include "cvarl/world/trajectory_hash.h"

namespace cvarl::env {
namespace {

std::uint64_t run_hash(std::uint64_t seed, int steps) {
  Env env = make_simulation_env(world::default_world_spec());
  RandomHoldPolicy policy(env.num_robots(), seed);
  std::vector<world::Action> act(env.num_robots());
  world::TrajectoryHash h;
  std::uint64_t episode = seed;
  const StepResult* r = &env.reset(episode);
  for (int k = 0; k < steps; ++k) {
    policy.act(act);
    r = &env.step(act);
    h.add(env.state());
    for (const auto& o : r->obs)
      for (const auto& f : o.targets) h.add_bytes(f.v.data(), sizeof(double) * f.size());
    if (r->terminated || r->truncated) r = &env.reset(++episode);
  }
  return h.value();
}

TEST(Env, SameSeedSameTrajectoryOtherSeedAnother) {
  EXPECT_EQ(run_hash(11, 3000), run_hash(11, 3000));
  EXPECT_NE(run_hash(11, 3000), run_hash(12, 3000));
}

TEST(Env, StartStatesLieInTheStartRegions) {
  const world::WorldSpec spec = world::default_world_spec();
  Env env = make_simulation_env(spec);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    env.reset(seed);
    const world::WorldState& s = env.state();
    for (size_t i = 0; i < spec.robots.size(); ++i) {
      const world::Region& r = spec.robots[i].start;
      EXPECT_GE(s.robots[i].pose.x, r.x_min);
      EXPECT_LE(s.robots[i].pose.x, r.x_max);
      EXPECT_GE(s.robots[i].pose.theta, r.theta_min);
      EXPECT_LE(s.robots[i].pose.theta, r.theta_max);
    }
    EXPECT_GE(s.ball.x, spec.ball_start.x_min);
    EXPECT_LE(s.ball.x, spec.ball_start.x_max);
  }
}

// With corner fillets, starts that would put a body or the ball into one are
// drawn again: paper.toml's passer starts next to a goal-line corner, and a
// 0.9 m fillet cuts into its start region (bodies up to x + y = 2.8 there,
// the fillet's line at x + y = 2.6).
TEST(Env, StartStatesKeepClearOfTheCornerFillets) {
  world::WorldSpec spec = world::default_world_spec();
  spec.field.corner_fillet = 0.9;
  Env env = make_simulation_env(spec);
  int near_the_line = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    env.reset(seed);
    const world::WorldState& s = env.state();
    for (const world::CornerFillet& f : world::corner_fillets(spec.field)) {
      for (size_t i = 0; i < spec.robots.size(); ++i) {
        const double d = world::fillet_depth(f, world::body_box(spec.robots[i], s.robots[i].pose));
        EXPECT_LE(d, 0.0) << "seed " << seed << ", robot " << i;
        if (d > -0.1) ++near_the_line;
      }
      EXPECT_LE(world::fillet_depth(f, s.ball.x, s.ball.y, spec.ball.radius), 0.0);
    }
  }
  EXPECT_GT(near_the_line, 3);  // the region does reach the fillet
}

// A start region that a fillet covers whole is an input error that says so.
TEST(Env, AStartRegionInsideAFilletIsAnInputError) {
  world::WorldSpec spec = world::default_world_spec();
  spec.field.corner_fillet = 0.9;  // its line at x + y = 2.6 in the +x+y corner
  spec.robots[0].start = {1.55, 1.6, 1.05, 1.1, 0.0, 0.1};
  Env env = make_simulation_env(spec);
  try {
    env.reset(1);
    ADD_FAILURE() << "a start inside the fillet was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corner fillets"), std::string::npos) << e.what();
  }
}

TEST(Env, ObservationsFollowTheDocumentedLayoutAndEncoding) {
  world::WorldSpec spec = world::default_world_spec();
  spec.camera.noise_std = 0.0;  // the encoding's ranges are those of the noiseless features
  Env env = make_simulation_env(spec);
  RandomHoldPolicy policy(env.num_robots(), 3);
  std::vector<world::Action> act(env.num_robots());
  const StepResult* r = &env.reset(3);
  int visible = 0, hidden = 0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(r->obs.size(), 2u);
    ASSERT_EQ(r->rewards.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      const auto& t = r->obs[i].targets;
      ASSERT_EQ(t.size(), 3u);
      EXPECT_EQ(t[0].size(), 4);
      EXPECT_EQ(t[1].size(), 11);
      EXPECT_EQ(t[2].size(), 5);
      EXPECT_EQ(t[2].robot, 1 - i);
      for (const auto& f : t) {
        if (!f.visible) {
          ++hidden;
          for (double v : f.v) ASSERT_EQ(v, 0.0);
          continue;
        }
        ++visible;
        ASSERT_GE(f.v[0], -1.0);
        ASSERT_LE(f.v[0], 1.0);
        ASSERT_GT(f.kind == world::TargetKind::Goal ? f.v[10] : f.v[2], 0.0);
      }
    }
    policy.act(act);
    r = &env.step(act);
    if (r->terminated || r->truncated) r = &env.reset(k);
  }
  EXPECT_GT(visible, 1000);
  EXPECT_GT(hidden, 1000);
}

TEST(Env, TruncatesAtTheStepLimit) {
  world::WorldSpec spec = world::default_world_spec();
  spec.step_limit = 25;
  Env env = make_simulation_env(spec);
  env.reset(1);
  const std::vector<world::Action> stop(2);
  for (int k = 1; k <= 25; ++k) {
    const StepResult& r = env.step(stop);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, k == 25) << k;
  }
}

TEST(Env, BlindRobotSeesNothingAndTheOtherRobotIsUnchanged) {
  world::WorldSpec spec = world::default_world_spec();
  spec.camera.noise_std = 0.0;  // a blind robot draws no noise, which would shift the stream
  Env blind = make_simulation_env(spec), full = make_simulation_env(spec);
  const std::vector<char> off = {0, 1};
  blind.set_blind(off);
  RandomHoldPolicy policy(2, 5);
  std::vector<world::Action> act(2);
  const StepResult* a = &blind.reset(3);
  const StepResult* b = &full.reset(3);
  int seen_by_full = 0;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(a->obs[1].targets.size(), b->obs[1].targets.size());
    for (size_t t = 0; t < a->obs[1].targets.size(); ++t) {
      const world::Features& f = a->obs[1].targets[t];
      ASSERT_FALSE(f.visible);
      ASSERT_EQ(f.kind, b->obs[1].targets[t].kind);
      ASSERT_EQ(f.robot, b->obs[1].targets[t].robot);
      for (double x : f.v) ASSERT_EQ(x, 0.0);
      seen_by_full += b->obs[1].targets[t].visible ? 1 : 0;
      ASSERT_EQ(a->obs[0].targets[t].visible, b->obs[0].targets[t].visible);
      ASSERT_EQ(a->obs[0].targets[t].v, b->obs[0].targets[t].v);
    }
    ASSERT_EQ(a->terminated, b->terminated);
    if (a->terminated || a->truncated) {
      a = &blind.reset(4 + k);
      b = &full.reset(4 + k);
      continue;
    }
    policy.act(act);
    a = &blind.step(act);
    b = &full.step(act);
  }
  EXPECT_GT(seen_by_full, 0);  // robot 1 would have seen something
  // Switched back on, robot 1 sees what the full env's robot 1 sees.
  blind.set_blind({});
  a = &blind.reset(9);
  b = &full.reset(9);
  for (size_t t = 0; t < a->obs[1].targets.size(); ++t)
    EXPECT_EQ(a->obs[1].targets[t].v, b->obs[1].targets[t].v);
  const std::vector<char> wrong = {1};
  EXPECT_THROW(blind.set_blind(wrong), std::invalid_argument);
}

TEST(FeatureColumns, NamesMatchTheFeatureSizes) {
  const world::WorldSpec spec = world::default_world_spec();
  const auto cols = csv_columns(spec);
  // episode, t, 2 x 2 actions, 2 observers x ((4+1) + (11+1) + (5+1)).
  EXPECT_EQ(cols.size(), 2u + 4u + 2u * 23u);
  EXPECT_EQ(cols[2], "passer.u_v");
  EXPECT_EQ(cols[6], "passer.ball.cx");
  EXPECT_EQ(cols[10], "passer.ball.visible");
  EXPECT_EQ(cols[21], "passer.goal.area");
  EXPECT_EQ(cols[23], "passer.shooter.cx");
  EXPECT_EQ(cols[27], "passer.shooter.heading");
  EXPECT_EQ(cols.back(), "shooter.passer.visible");
}

}  // namespace
}  // namespace cvarl::env
