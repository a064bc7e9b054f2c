// `cvarl run`: the whole protocol into a run directory (docs/formats.md):
//   DIR/config.toml        the resolved config
//   DIR/results.json       table1, evaluation, table2, comparison, swap
//   DIR/curves.csv         learning curves (success per window of trials)
//   DIR/models/<observer>_<target>_<phase>.json   the identified models
//   DIR/agents/<method>_<robot>.json              the learned agents (Q tables)
//   DIR/provenance.json    git commit, seed, versions, machine, wall times
// results.json holds no times or paths, so the same seed gives the same bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace cvarl::experiment {

struct RunOptions {
  std::filesystem::path config;
  std::filesystem::path out;
  std::uint64_t seed = 1;
  std::string world = "both";  // "sim", "real" or "both"
  bool baselines = true;
};

// Returns the process exit code.
int run_experiment(const RunOptions& opt);

}  // namespace cvarl::experiment
