// Crash safety for `cvarl run` (docs/formats.md, "Checkpoint directory"):
// the run checkpoints into DIR/checkpoint/ between phases and every few
// trials inside the long ones, and `cvarl run --resume DIR` finishes it with
// the same results.json bytes as an uninterrupted run.
//
// Why that works: every trial has its own engine seeded by trial_seed(), and
// every environment and state source is reset at a trial's start, so the
// state of a run at a trial boundary is only (a) the agents' quantisers,
// Q tables and visit counts, (b) the trials recorded so far and (c) the
// outcomes so far. A checkpoint holds exactly these, bit-exactly: doubles in
// JSON are written with nlohmann's round-trip formatting and parsed back by
// strtod (the same bits), recorded trials in a little-endian binary file.
//
// The run is a fixed sequence of named steps ("sim.estimate",
// "cva.passer.modules", ..., "real.after"). A finished step's payload goes
// to steps/<name>.json once; the step in progress lives in the manifest
// state.json, rewritten every `every` trials. Every file is written to a
// temporary and renamed (core/atomic_file.h), and the manifest is written
// last, so a kill -9 at any moment leaves either the old or the new
// checkpoint. Resuming replays the finished steps from their payloads and
// continues the step in progress from its last saved trial.
#pragma once

#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cvarl/core/progress.h"
#include "cvarl/experiment/protocol.h"
// What a checkpoint's payloads are made of, and the loop that writes them:
// every user of a checkpoint needs them.
#include "cvarl/experiment/agent_payload.h"
#include "cvarl/experiment/checkpoint_json.h"
#include "cvarl/experiment/checkpointed_trials.h"
#include "cvarl/experiment/step_store.h"
#include "cvarl/experiment/trials_file.h"

namespace cvarl::experiment {

// The schema versions of the checkpoint's records (docs/formats.md,
// "Checkpoint directory"). Each rises whenever that record's keys (or, for
// the binary trials file, its fields) change, and a reader refuses every
// version but its own with one line naming the file, the version found and
// the one expected: `cvarl run --resume` then exits 2. The trials file's
// is kTrialsVersion (trials_file.h).
inline constexpr int kManifestVersion = 2;  // state.json ("cvarl.checkpoint")
inline constexpr int kStepVersion = 3;      // steps/<step>.json ("cvarl.checkpoint_step")

// Thrown by Checkpoint after its `stop_after`-th checkpoint: the in-process
// stand-in for a kill (tests).
struct CheckpointStop : std::exception {
  const char* what() const noexcept override { return "stopped after a checkpoint (test hook)"; }
};

struct CheckpointOptions {
  // Trials between checkpoints inside a phase: simulation phases (a trial
  // takes about a millisecond) and the real world's (about a second).
  int every_sim = 500;
  int every_real = 10;
  // Test hook: throw CheckpointStop right after this many checkpoints (0: never).
  int stop_after = 0;
  // Test hook: raise SIGKILL right after this many checkpoints (0: never);
  // `cvarl run` reads it from the environment variable CVARL_TEST_KILL_AT.
  int kill_at = 0;
};

class Checkpoint final : public StepStore {
 public:
  // A new checkpoint in `dir` (any old one there is removed). `identity`
  // (seed, world, config text, ...) is stored in the manifest for --resume.
  static std::unique_ptr<Checkpoint> create(const std::filesystem::path& dir,
                                            nlohmann::json identity, CheckpointOptions options);
  // Opens the checkpoint in `dir` to resume it. InputError (one line naming
  // the file and key) when there is none or it is damaged.
  static std::unique_ptr<Checkpoint> open(const std::filesystem::path& dir,
                                          CheckpointOptions options);
  // True when dir/state.json exists.
  static bool exists(const std::filesystem::path& dir);
  // True when the checkpoint in `dir` says its run finished. Reads the
  // manifest only (open() also tidies the directory for a resume, which a
  // query about a run still writing it must not do).
  static bool complete_at(const std::filesystem::path& dir);

  const nlohmann::json& identity() const { return identity_; }
  const CheckpointOptions& options() const { return options_; }
  // The run finished (complete() was called); nothing is left to resume.
  bool is_complete() const { return complete_; }

  // ---- StepStore ------------------------------------------------------
  // Steps may be finished and saved from several threads at once (`cvarl run
  // --threads`: the methods of the simulation in parallel). The manifest
  // holds one step in progress, the last one saved: a kill then loses the
  // unsaved progress of the other steps running at that moment, never a
  // finished step. Every finish() and save_partial() writes the manifest
  // (a checkpoint); payloads live in steps/<step>.json, recorded trials in
  // records/<name>.bin; source_of() is "<dir>/steps/<step>.json" for a
  // finished step, else "<dir>/state.json: partial step <step>".
  bool keeps() const override { return true; }
  int every_sim() const override { return options_.every_sim; }
  int every_real() const override { return options_.every_real; }
  bool finished(const std::string& step) const override;
  nlohmann::json load(const std::string& step) const override;
  void finish(const std::string& step, const nlohmann::json& payload) override;
  nlohmann::json partial(const std::string& step) const override;
  void save_partial(const std::string& step, nlohmann::json payload) override;
  std::string source_of(const std::string& step) const override;
  std::string write_records(const std::string& name, const std::vector<TrialRecord>& trials,
                            size_t from, size_t to) override;
  void read_records(const std::string& name, std::vector<TrialRecord>& out) const override;

  // ---- the run's log --------------------------------------------------
  // The Progress records of the processes before this one (run.log).
  const std::vector<Progress::Record>& earlier_history() const { return earlier_history_; }
  // Steps finished when this process opened the checkpoint, and the step in progress.
  int resumed_steps() const { return resumed_steps_; }
  std::string resumed_partial() const { return resumed_partial_; }

  // Checkpoints written by this process / by every process of the run.
  int written() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return written_;
  }
  int total_written() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return total_written_;
  }

  // The run is finished: the manifest says so and every other file goes.
  void complete();

 private:
  Checkpoint() = default;
  void commit();  // with mutex_ held (or before the checkpoint is shared)

  mutable std::mutex mutex_;  // guards the members below and the manifest file

  std::filesystem::path dir_;
  nlohmann::json identity_;
  CheckpointOptions options_;
  std::vector<std::string> finished_;
  nlohmann::json partial_;  // {"step": name, "payload": {...}} or null
  std::vector<Progress::Record> earlier_history_;
  nlohmann::json history_ = nlohmann::json::array();  // as in the last manifest
  int resumed_steps_ = 0;
  std::string resumed_partial_;
  int written_ = 0;
  int total_written_ = 0;
  bool complete_ = false;
};

// Marks the checkpoint in `dir` complete (when `cvarl run` writes its report
// after the results, it completes the checkpoint only after the report).
void complete_checkpoint(const std::filesystem::path& dir);

}  // namespace cvarl::experiment
