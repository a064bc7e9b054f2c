// The engines that run a sweep's tasks (docs/sweeps.md), and the states of
// its tasks as their run directories show them:
//   done         results.json and a finished checkpoint: never run again
//   running      a `cvarl run` of it is alive (local: its process; Slurm:
//                its array task is running)
//   queued       Slurm: its array task waits in the queue
//   interrupted  started, not finished, no exit code (killed): it resumes
//                from its checkpoint (or starts again when it has none)
//   failed       its last `cvarl run` exited non-zero (DIR/<task>/task.log)
//   pending      never started
// Each task's `cvarl run` writes its output to <task>/task.log; the engine
// writes <task>/task.state ("running <engine> <id>", then "exit <code>").
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sweep_manifest.h"

namespace cvarl::app::sweep {

// Array tasks of the sweep's Slurm jobs still in the queue ("123_4" ->
// "RUNNING", "PENDING", ...); nullopt when squeue could not say.
using ActiveTasks = std::map<std::string, std::string>;

// Sets every task's state from its directory (and, for Slurm, `active`).
void refresh_states(const std::filesystem::path& dir, Manifest& m,
                    const std::optional<ActiveTasks>& active = ActiveTasks{});
std::size_t count_state(const Manifest& m, const std::string& state);
// One line of counts and a row per task (cvarl sweep --status).
std::string status_text(const std::filesystem::path& dir, const Manifest& m);

// An exclusive lock on DIR/sweep.lock, held for the process's life and
// inherited by the tasks it starts; InputError when another process holds it.
void lock_sweep(const std::filesystem::path& dir, const std::string& what);

// The running program (/proc/self/exe): what every task runs.
std::filesystem::path cvarl_executable();

// The local engine: every unfinished task as a child process, `jobs` at a
// time (0: one per core), threads split over the cores; one progress line.
// Returns when all have ended; RunError naming the failed ones.
void run_local(const std::filesystem::path& dir, Manifest& m, int jobs);

// The Slurm engine: writes DIR/sweep.sbatch (one array task per sweep task)
// and submits the unfinished tasks that are not in the queue already.
void submit_slurm(const std::filesystem::path& dir, Manifest& m);
// The sweep's array tasks still in the queue (squeue).
std::optional<ActiveTasks> slurm_active(const Manifest& m);
// Follows the sweep until every task is done, resubmitting the tasks that
// ended unfinished (they resume from their checkpoints) at most `retries`
// times; RunError naming the tasks left.
void wait_slurm(const std::filesystem::path& dir, Manifest& m, double poll_seconds, int retries);

}  // namespace cvarl::app::sweep
