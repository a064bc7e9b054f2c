// DIR/sweep.json, the manifest of a sweep (docs/sweeps.md): the plan (what
// makes the sweep: config, seeds, --set, --grid, run flags, each point's
// effective config), the tasks with their last seen state, the engine and,
// for Slurm, its job options and submissions. Written atomically; a sweep
// started again into the same directory must have the same plan.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sweep_plan.h"

namespace cvarl::app::sweep {

inline constexpr const char* kManifestFormat = "cvarl.sweep";
inline constexpr int kManifestVersion = 1;

struct SlurmOptions {
  std::string partition;  // "" : the cluster's default partition
  std::string time = "0:20:00";
  std::string mem = "600M";
  int cpus_per_task = 1;
};

struct Submission {
  std::string job_id;
  std::string array;  // the array indices submitted ("0-15", "3,7")
};

struct TaskEntry {
  std::size_t point = 0;
  std::uint64_t seed = 0;
  std::string dir;                // relative to the sweep directory
  std::string state = "pending";  // see sweep_engines.h
};

struct PointEntry {
  std::string name, label;
};

struct Manifest {
  nlohmann::json plan;  // the sweep's identity (compared on a restart)
  std::vector<PointEntry> points;
  std::vector<TaskEntry> tasks;
  std::vector<std::string> run_flags;
  std::string engine = "local";
  SlurmOptions slurm;
  std::vector<Submission> submissions;
};

// The indices of a Slurm --array list ("0-3,7"), each below `tasks`;
// nullopt when the list is not one.
std::optional<std::vector<std::size_t>> array_indices(const std::string& list, std::size_t tasks);

Manifest manifest_from_plan(const Plan& plan);
nlohmann::json manifest_json(const Manifest& m);

// DIR/sweep.json; InputError (one line naming the file and key) when it is
// missing or damaged.
Manifest load_manifest(const std::filesystem::path& dir);
void save_manifest(const std::filesystem::path& dir, const Manifest& m);

// Creates the sweep directory for `plan` (task folders and their task.toml)
// and returns its manifest: a new one, or the one already there when it has
// the same plan. Takes the sweep's lock (lock_sweep) before it writes.
// InputError when DIR holds another sweep or other files, or is locked.
Manifest prepare_sweep_dir(const std::filesystem::path& dir, const Plan& plan);

}  // namespace cvarl::app::sweep
