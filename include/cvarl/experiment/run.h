// `cvarl run`: the whole protocol into a run directory (docs/formats.md):
//   DIR/config.toml        the resolved config
//   DIR/results.json       table1, evaluation, table2, comparison, swap
//   DIR/curves.csv         learning curves (success per window of trials)
//   DIR/models/<observer>_<target>_<phase>.json   the identified models
//   DIR/agents/<method>_<robot>.json              the learned agents (Q tables)
//   DIR/provenance.json    git commit, seed, versions, machine, wall times
//   DIR/checkpoint/        the state to resume a killed run (checkpoint.h)
// results.json holds no times or paths, so the same seed gives the same bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "cvarl/experiment/checkpoint.h"

namespace cvarl::experiment {

struct RunOptions {
  std::filesystem::path config;
  std::filesystem::path out;
  std::uint64_t seed = 1;
  std::string world = "both";  // "sim", "real" or "both"
  bool baselines = true;
  // Threads for the simulation's methods (protocol.h run_simulation); not
  // part of the run's identity: results.json is the same for every count.
  int threads = 1;

  // Resume the run in `out` from its checkpoint: config, seed, world and
  // baselines come from it. An option marked given below must then agree
  // with the run's (InputError otherwise).
  bool resume = false;
  bool config_given = false, seed_given = false, world_given = false, baselines_given = false;
  // Checkpoints into out/checkpoint (intervals, test hooks); none when false.
  bool checkpoints = true;
  CheckpointOptions checkpoint;
  // Leave the checkpoint incomplete after the results (the caller writes
  // more, e.g. the report, then calls complete_checkpoint).
  bool defer_complete = false;
};

// Returns the process exit code.
int run_experiment(const RunOptions& opt);

// True when `dir` holds a run whose checkpoint is marked complete.
bool run_is_complete(const std::filesystem::path& dir);

}  // namespace cvarl::experiment
