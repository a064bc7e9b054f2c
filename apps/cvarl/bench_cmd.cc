// `cvarl bench world`: whole-program speed of the computer simulation: N
// steps of all robots with every camera feature under the random policy,
// resetting at the end of each trial; prints steps per second.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "command.h"
#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/env/random_policy.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/world/spec_toml.h"

namespace {

struct Options {
  std::string what;
  std::string config = std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml";
  std::int64_t steps = 1000000;
  std::uint64_t seed = 1;
};

int bench_world(const Options& o) {
  if (o.steps <= 0) throw cvarl::InputError("--steps: must be > 0");
  const cvarl::world::WorldSpec spec = cvarl::world::load_world_spec(o.config);
  cvarl::env::Env env = cvarl::env::make_simulation_env(spec);
  cvarl::env::RandomHoldPolicy policy(env.num_robots(), o.seed);
  std::vector<cvarl::world::Action> actions(env.num_robots());
  std::uint64_t episode = o.seed;
  env.reset(episode);
  std::int64_t trials = 1;
  double checksum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (std::int64_t i = 0; i < o.steps; ++i) {
    policy.act(actions);
    const cvarl::env::StepResult& r = env.step(actions);
    checksum += r.obs[0].targets[0].v[0];
    if (r.terminated || r.truncated) {
      env.reset(++episode);
      ++trials;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double n = static_cast<double>(o.steps);
  // Wall-clock rate first; the CPU-time rate is the single-core speed when
  // the machine is shared with other work.
  std::printf(
      "world: %lld steps (%lld trials, %d robots, all camera features) in %.3f s: %.0f steps/s "
      "(CPU %.3f s: %.0f steps/s per core)\n",
      static_cast<long long>(o.steps), static_cast<long long>(trials), env.num_robots(), secs,
      n / secs, cpu, cpu > 0 ? n / cpu : 0.0);
  if (checksum != checksum) return 1;  // keeps the loop from being optimised away
  return 0;
}

cvarl::app::Command kBench("bench", "Measure the speed of a part of the system", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("what", o->what, "What to measure: world")->required();
  sub.add_option("--config", o->config, "World config (TOML)")->capture_default_str();
  sub.add_option("--steps", o->steps, "Steps to run")->capture_default_str();
  sub.add_option("--seed", o->seed, "Random seed")
      ->check(cvarl::app::seed_validator())
      ->capture_default_str();
  sub.footer("Example: cvarl bench world --steps 1000000");
  return [o] {
    if (o->what == "world") return bench_world(*o);
    throw cvarl::InputError("bench: unknown target \"" + cvarl::printable(o->what) +
                            "\" (known: world)");
  };
});

}  // namespace
