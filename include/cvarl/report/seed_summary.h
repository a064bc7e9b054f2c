// `cvarl summarize`: Table 2 and the simulation's evaluation over several
// runs of one config with different seeds, as the mean and its standard
// error, beside the paper; and, against a second set of runs, the
// differences paired by seed (docs/report.md, "Summaries over seeds").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cvarl/report/run_data.h"

namespace cvarl::report {

struct MeanSe {
  double mean = 0;
  double se = 0;  // standard deviation (n - 1) / sqrt(n); 0 for fewer than two values
  int n = 0;
};

MeanSe mean_se(const std::vector<double>& values);

struct SummaryRun {
  std::filesystem::path dir;
  Results results;
};

// Reads DIR/results.json of each directory. InputError, naming the
// directory, when one is not a run directory, when two runs share a seed,
// when some runs have real-environment results (table2) and others do not,
// or when their batches differ in their numbers of trials.
std::vector<SummaryRun> load_summary_runs(const std::vector<std::filesystem::path>& dirs);

// The summary as Markdown: the mean table, the per-run table and, when
// `against` is not empty, the paired differences (runs - against) over the
// seeds both sets have. InputError when `against` shares no seed with
// `runs`, or has real results where `runs` has none (or the other way).
std::string summary_markdown(const std::vector<SummaryRun>& runs,
                             const std::vector<SummaryRun>& against = {});

}  // namespace cvarl::report
