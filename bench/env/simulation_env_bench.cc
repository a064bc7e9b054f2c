// Speed of the whole computer simulation: physics, both robots' cameras
// with every feature, and the referee, per control step; and the camera
// alone.
#include <benchmark/benchmark.h>

#include <vector>

#include "cvarl/env/keeper_policy.h"
#include "cvarl/env/random_policy.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/vision/pinhole_camera.h"
#include "cvarl/world/scenes.h"
#include "cvarl/world/spec_toml.h"

namespace {

using namespace cvarl;

// Arg: the camera's noise_std in hundredths (paper.toml: 1).
void BM_SimulationEnvStep(benchmark::State& st) {
  world::WorldSpec spec = world::default_world_spec();
  spec.camera.noise_std = 0.01 * static_cast<double>(st.range(0));
  env::Env e = env::make_simulation_env(spec);
  env::RandomHoldPolicy policy(e.num_robots(), 1);
  std::vector<world::Action> act(e.num_robots());
  std::uint64_t seed = 1;
  e.reset(seed);
  for (auto _ : st) {
    policy.act(act);
    const env::StepResult& r = e.step(act);
    benchmark::DoNotOptimize(r.obs[0].targets[0].v[0]);
    if (r.terminated || r.truncated) e.reset(++seed);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_SimulationEnvStep)->Arg(0)->Arg(1);

// Arg: robots in the world (world/scenes.h: passer, shooter, goalkeeper,
// then more shooters and passers), each with every camera feature; the
// goalkeeper plays the scripted keeper, the others random actions. Steps/s
// of the whole environment as the robot count grows.
void BM_SimulationEnvStepRobots(benchmark::State& st) {
  const world::WorldSpec spec = world::world_spec_with_robots(static_cast<int>(st.range(0)));
  env::Env e = env::make_simulation_env(spec);
  env::RandomHoldPolicy policy(e.num_robots(), 1);
  const env::KeeperPolicy keeper(spec);
  std::vector<world::Action> act(e.num_robots());
  std::uint64_t seed = 1;
  e.reset(seed);
  for (auto _ : st) {
    policy.act(act);
    keeper.act_goalkeepers(e.state(), act);
    const env::StepResult& r = e.step(act);
    benchmark::DoNotOptimize(r.obs[0].targets[0].v[0]);
    if (r.terminated || r.truncated) e.reset(++seed);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_SimulationEnvStepRobots)->Arg(2)->Arg(3)->Arg(4)->Arg(6);

// Arg: the camera's noise_std in hundredths (paper.toml: 1, i.e. 0.01).
void BM_PinholeObserveOneRobot(benchmark::State& st) {
  world::WorldSpec spec = world::default_world_spec();
  spec.camera.noise_std = 0.01 * static_cast<double>(st.range(0));
  vision::PinholeCamera cam(spec);
  world::WorldState s;
  s.robots.resize(2);
  s.robots[0].pose = {-1.0, 0.0, 0.1};
  s.robots[1].pose = {0.6, 0.2, 3.0};
  s.ball = {-0.3, 0.1, 0, 0};
  world::Observation o;
  for (auto _ : st) {
    cam.observe(s, 0, o);
    benchmark::DoNotOptimize(o.targets[1].v[10]);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_PinholeObserveOneRobot)->Arg(0)->Arg(1);

}  // namespace
