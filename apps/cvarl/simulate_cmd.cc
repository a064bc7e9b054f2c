// `cvarl simulate`: runs the computer-simulation world under a policy and
// writes one CSV row per step (columns: docs/world.md, "CSV columns"), the
// random-action data of the estimating phase that `cvarl identify` reads.
#include <cstdio>
#include <string>
#include <vector>

#include "command.h"
#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"
#include "cvarl/core/random.h"
#include "cvarl/env/keeper_policy.h"
#include "cvarl/env/random_policy.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/env/step_csv.h"
#include "cvarl/world/spec_toml.h"

namespace {

struct Options {
  std::string config = std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml";
  std::uint64_t seed = 1;
  int episodes = 10;
  std::string policy = "random";
  std::string out;
};

int run(const Options& o) {
  if (o.episodes <= 0) throw cvarl::InputError("--episodes: must be > 0");
  if (o.policy != "random") throw cvarl::InputError("--policy: only \"random\" is supported");
  const cvarl::world::WorldSpec spec = cvarl::world::load_world_spec(o.config);
  cvarl::env::Env env = cvarl::env::make_simulation_env(spec);
  const int n = env.num_robots();
  cvarl::env::RandomHoldPolicy policy(n, 0);
  const cvarl::env::KeeperPolicy keeper(spec);
  cvarl::env::StepCsv csv(spec);
  std::vector<cvarl::world::Action> actions(n);
  cvarl::Progress progress("simulate", o.episodes, "episodes");
  for (int e = 0; e < o.episodes; ++e) {
    // Episode e's seeds: the world from mix(seed, e), the policy from a second mix.
    const std::uint64_t s = cvarl::mix_seed(o.seed * 1000003ULL + static_cast<unsigned>(e));
    const cvarl::env::StepResult* r = &env.reset(s);
    policy.reset(cvarl::mix_seed(s));
    for (std::int64_t t = 0;; ++t) {
      policy.act(actions);
      keeper.act_goalkeepers(env.state(), actions);
      csv.add_row(e, t, actions, r->obs);
      r = &env.step(actions);
      if (r->terminated || r->truncated) break;
    }
    progress.update(e + 1);
  }
  progress.finish();
  cvarl::write_file_atomic(o.out, csv.text());
  std::fprintf(stderr, "simulate: %d episodes, %lld rows -> %s\n", o.episodes,
               static_cast<long long>(csv.rows()), o.out.c_str());
  return 0;
}

cvarl::app::Command kSimulate(
    "simulate", "Run the simulated soccer world and write per-step CSV data", [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--config", o->config, "World config (TOML)")->capture_default_str();
      sub.add_option("--seed", o->seed, "Random seed")
          ->check(cvarl::app::seed_validator())
          ->capture_default_str();
      sub.add_option("--episodes", o->episodes, "Number of trials")->capture_default_str();
      sub.add_option("--policy", o->policy,
                     "Policy: random (hold a random action 1-10 steps); goalkeepers play the "
                     "scripted keeper")
          ->capture_default_str();
      sub.add_option("--out", o->out, "Output CSV file")->required();
      sub.footer(
          "Example: cvarl simulate --config configs/paper.toml --seed 1 --episodes 20 "
          "--policy random --out sim.csv");
      return [o] { return run(*o); };
    });

}  // namespace
