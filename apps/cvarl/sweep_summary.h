// DIR/summary.md of a finished sweep (docs/sweeps.md): per grid point the
// means over the seeds ± their standard errors (report/seed_summary.h),
// and each point after the first paired by seed against the first. No
// path or time in it: the same results give the same bytes, whichever
// engine ran them.
#pragma once

#include <filesystem>
#include <string>

#include "sweep_manifest.h"

namespace cvarl::app::sweep {

// InputError naming the unfinished tasks when some task is not done.
std::string sweep_summary(const std::filesystem::path& dir, const Manifest& m);

// Writes DIR/summary.md and the same as a page, DIR/summary.html, each
// atomically, and returns the Markdown's path.
std::filesystem::path write_sweep_summary(const std::filesystem::path& dir, const Manifest& m);

}  // namespace cvarl::app::sweep
