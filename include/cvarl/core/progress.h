// Progress reporting on stderr for long phases: a redrawn bar with rate and
// ETA on a terminal, a plain line every few seconds otherwise, nothing when
// quiet. Never writes to stdout, so piped results stay clean.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace cvarl {

class Progress {
 public:
  // `total` units of work (trials, steps, ...) named `unit`.
  Progress(std::string label, std::int64_t total, std::string unit = "trials");
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Marks `done` units complete (absolute, not an increment).
  void update(std::int64_t done);
  // Finishes the bar with a final line.
  void finish();

  // Every finished bar of the process, in the order they finished: what
  // `cvarl run` writes to its run.log and to the per-phase wall times of
  // provenance.json. Bars may run and finish on several threads at once
  // (`cvarl run --threads`); the history is a copy taken under a lock.
  struct Record {
    std::string label, unit;
    std::int64_t done = 0;
    double seconds = 0;
  };
  static std::vector<Record> history();
  static void clear_history();

  // Global switch set by --quiet.
  static void set_quiet(bool quiet);
  static bool quiet();

 private:
  void draw(bool final);
  std::string label_;
  std::string unit_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace cvarl
