// `cvarl summarize DIR... [--against DIR...] [--out FILE]`: Table 2 and the
// simulation's evaluation over runs of several seeds, mean ± standard
// error beside the paper, and paired differences against a second set of
// runs (docs/report.md, "Summaries over seeds").
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "cvarl/core/atomic_file.h"
#include "cvarl/report/seed_summary.h"

namespace {

struct SummarizeArgs {
  std::vector<std::string> dirs, against;
  std::string out;
};

std::vector<std::filesystem::path> paths(const std::vector<std::string>& v) {
  return {v.begin(), v.end()};
}

cvarl::app::Command kSummarize(
    "summarize",
    "Table 2 over the runs of several seeds: means, standard errors, paired differences",
    [](CLI::App& sub) {
      auto args = std::make_shared<SummarizeArgs>();
      sub.add_option("DIR", args->dirs, "Run directories written by `cvarl run`, one per seed")
          ->required();
      sub.add_option("--against", args->against,
                     "Run directories of another config: differences paired by seed");
      sub.add_option("--out", args->out, "Write the Markdown here instead of to stdout");
      sub.footer(
          "Reads DIR/results.json of each run. Prints Markdown: Table 2 (or, for --world sim\n"
          "runs, the simulation's evaluation) as the mean over the runs and its standard error,\n"
          "beside the paper; each run's figures; with --against, the differences seed by seed.\n"
          "Example: cvarl summarize runs/a/s* --against runs/b/s*");
      return [args] {
        const auto runs = cvarl::report::load_summary_runs(paths(args->dirs));
        const auto against = args->against.empty()
                                 ? std::vector<cvarl::report::SummaryRun>{}
                                 : cvarl::report::load_summary_runs(paths(args->against));
        const std::string md = cvarl::report::summary_markdown(runs, against);
        if (args->out.empty()) {
          std::fwrite(md.data(), 1, md.size(), stdout);
        } else {
          cvarl::write_file_atomic(args->out, md);
          std::fprintf(stderr, "cvarl summarize: wrote %s\n", args->out.c_str());
        }
        return 0;
      };
    });

}  // namespace
