// Speed of the kinematic world alone (no cameras): one control step of two
// robots and the ball under held random actions.
#include <benchmark/benchmark.h>

#include <vector>

#include "cvarl/core/random.h"
#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/spec_toml.h"

namespace {

using namespace cvarl::world;

void BM_KinematicStep(benchmark::State& st) {
  const WorldSpec spec = default_world_spec();
  KinematicPhysics physics(spec);
  WorldState start;
  start.robots.resize(2);
  start.robots[0].pose = {-1.0, 0.0, 0.0};
  start.robots[1].pose = {0.6, 0.2, 3.0};
  start.ball = {-0.4, 0.0, 0, 0};
  physics.reset(start, 0);
  cvarl::Rng rng(1);
  std::vector<Action> act(2);
  std::int64_t k = 0;
  for (auto _ : st) {
    if (k % 5 == 0)
      for (auto& a : act) a = kActions[cvarl::uniform_int(rng, kNumActions)];
    if (++k % 1000 == 0) physics.reset(start, 0);
    physics.step(act);
    benchmark::DoNotOptimize(physics.state().ball.x);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_KinematicStep);

}  // namespace
