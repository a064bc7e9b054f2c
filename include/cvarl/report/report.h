// `cvarl report DIR`: rebuilds the tables, figures, replays and report.html
// of a run directory from what the run wrote, without re-running it
// (docs/report.md lists every file). Deterministic: the same run directory
// gives byte-identical outputs (no times, no absolute paths).
#pragma once

#include <filesystem>
#include <vector>

#include "cvarl/report/replay_gif.h"

namespace cvarl::report {

struct ReportOptions {
  bool gifs = true;  // write replays/*.gif (and embed them)
  GifOptions gif;
};

struct ReportOutput {
  std::filesystem::path html;                // DIR/report.html
  std::vector<std::filesystem::path> files;  // every file written, in order
};

// Throws InputError (exit 2) naming the file and key when the run directory
// or one of its files is missing or malformed.
ReportOutput write_report(const std::filesystem::path& run_dir, const ReportOptions& options = {});

}  // namespace cvarl::report
