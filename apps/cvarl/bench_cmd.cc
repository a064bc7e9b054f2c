// `cvarl bench world`: whole-program speed of the computer simulation: N
// steps of all robots with every camera feature under the random policy,
// resetting at the end of each trial; prints steps per second.
// `cvarl bench systems --set S`: writes the benchmark class's systems of set
// S as CSV records and true models (bench_systems.h), the input of
// bench/sysid/class_speed.sh.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "bench_systems.h"
#include "command.h"
#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/env/keeper_policy.h"
#include "cvarl/env/random_policy.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/world/spec_toml.h"

namespace {

struct Options {
  std::string what;
  std::string config = std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml";
  std::int64_t steps = 1000000;
  std::uint64_t seed = 1;
  int set = -1;     // systems: the set of the benchmark class
  std::string out;  // systems: the directory to write
};

int bench_world(const Options& o) {
  if (o.steps <= 0) throw cvarl::InputError("--steps: must be > 0");
  const cvarl::world::WorldSpec spec = cvarl::world::load_world_spec(o.config);
  cvarl::env::Env env = cvarl::env::make_simulation_env(spec);
  cvarl::env::RandomHoldPolicy policy(env.num_robots(), o.seed);
  const cvarl::env::KeeperPolicy keeper(spec);
  std::vector<cvarl::world::Action> actions(env.num_robots());
  std::uint64_t episode = o.seed;
  env.reset(episode);
  std::int64_t trials = 1;
  double checksum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (std::int64_t i = 0; i < o.steps; ++i) {
    policy.act(actions);
    keeper.act_goalkeepers(env.state(), actions);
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

// The flags that only one target reads, so that `bench world --set 3` or
// `bench systems --steps 9` is refused instead of silently ignored.
void check_flags(const CLI::App& sub, const std::string& what) {
  const bool world = what == "world";
  for (const char* flag : {"--config", "--steps", "--seed"}) {
    if (!world && sub.count(flag) > 0) {
      throw cvarl::InputError(std::string("bench ") + what + ": " + flag +
                              " applies to `bench world` only");
    }
  }
  for (const char* flag : {"--set", "--out"}) {
    if (world && sub.count(flag) > 0) {
      throw cvarl::InputError(std::string("bench world: ") + flag +
                              " applies to `bench systems` only");
    }
  }
}

cvarl::app::Command kBench("bench", "Measure the speed of a part of the system", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("what", o->what,
                 "What to measure: world (simulation steps per second), or systems (write the "
                 "benchmark-class records that bench/sysid/class_speed.sh times)")
      ->required();
  sub.add_option("--config", o->config, "world: world config (TOML)")->capture_default_str();
  sub.add_option("--steps", o->steps, "world: steps to run")->capture_default_str();
  sub.add_option("--seed", o->seed, "world: random seed")
      ->check(cvarl::app::seed_validator())
      ->capture_default_str();
  sub.add_option("--set", o->set,
                 "systems: set S of the benchmark class (system i has seed 1000003 S + i)")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  sub.add_option("--out", o->out, "systems: directory to write (default class-set-S)");
  sub.footer(
      "Examples:\n  cvarl bench world --steps 1000000\n  cvarl bench systems --set 1 --out "
      "class-set-1");
  return [o, &sub] {
    if (o->what != "world" && o->what != "systems") {
      throw cvarl::InputError("bench: unknown target \"" + cvarl::printable(o->what) +
                              "\" (known: world, systems)");
    }
    check_flags(sub, o->what);
    if (o->what == "world") return bench_world(*o);
    if (o->set < 0) throw cvarl::InputError("bench systems: --set S is required");
    return cvarl::app::bench_systems(
        o->set, o->out.empty() ? "class-set-" + std::to_string(o->set) : o->out);
  };
});

}  // namespace
