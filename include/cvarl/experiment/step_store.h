// What the protocol sees of a checkpoint: the run is a fixed sequence of
// named steps ("sim.estimate", "cva.passer.modules", ..., "real.after"),
// and each step asks its store whether it is finished (then restores its
// payload), or continues from a saved partial state, and hands its payload
// over when it ends. experiment/checkpoint.h is the store that keeps steps
// on disk; no_checkpoint() keeps nothing, so every step runs in full.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cvarl/experiment/rollout.h"  // TrialRecord

namespace cvarl::experiment {

class StepStore {
 public:
  virtual ~StepStore() = default;

  // False for no_checkpoint(): nothing is restored or saved, and a step may
  // skip building its payloads.
  virtual bool keeps() const = 0;
  // Trials between saves inside a simulation / a real-world step; 0: none.
  virtual int every_sim() const = 0;
  virtual int every_real() const = 0;

  // Every member below may be called from several threads at once for
  // different steps.
  virtual bool finished(const std::string& step) const = 0;
  // The payload of a finished step.
  virtual nlohmann::json load(const std::string& step) const = 0;
  // Marks `step` finished with `payload`.
  virtual void finish(const std::string& step, const nlohmann::json& payload) = 0;
  // The saved state of `step` when it is the step in progress, else null.
  virtual nlohmann::json partial(const std::string& step) const = 0;
  // Saves the state of the step in progress.
  virtual void save_partial(const std::string& step, nlohmann::json payload) = 0;
  // Where the payload of `step` is read from, to begin an error message.
  virtual std::string source_of(const std::string& step) const = 0;

  // Recorded trials [from, to) kept beside the payloads under `name`
  // (returned); read_records appends them to `out`.
  virtual std::string write_records(const std::string& name,
                                    const std::vector<TrialRecord>& trials, size_t from,
                                    size_t to) = 0;
  virtual void read_records(const std::string& name, std::vector<TrialRecord>& out) const = 0;
};

// The store that keeps nothing (a run with --no-checkpoint, the tests).
StepStore& no_checkpoint();

}  // namespace cvarl::experiment
