// `cvarl run`: the paper's whole experiment into a run directory.
#include <cstdio>
#include <memory>

#include "command.h"
#include "cvarl/experiment/run.h"
#include "cvarl/report/report.h"

namespace {
cvarl::app::Command kRun(
    "run", "Run the paper's protocol (simulation, then the real world) into a run directory",
    [](CLI::App& sub) {
      auto opt = std::make_shared<cvarl::experiment::RunOptions>();
      opt->config = CVARL_SOURCE_DIR "/configs/paper.toml";
      sub.add_option("--config", opt->config, "Experiment config (TOML)")->check(CLI::ExistingFile);
      sub.add_option("--seed", opt->seed, "Run seed; the same seed gives the same results.json");
      sub.add_option("--out", opt->out, "Run directory to write")->required();
      sub.add_option("--world", opt->world,
                     "sim: the simulation only; both: then transfer to the real world (default)")
          ->check(CLI::IsMember({"sim", "both"}));
      sub.add_flag("!--no-baselines", opt->baselines, "Skip the baseline comparison");
      auto report = std::make_shared<bool>(true);
      sub.add_flag("!--no-report", *report, "Do not write the tables, figures and report.html");
      sub.footer("Example: cvarl run --config configs/paper.toml --seed 1 --out runs/paper");
      return [opt, report] {
        int code = cvarl::experiment::run_experiment(*opt);
        if (code == 0 && *report) {
          cvarl::report::write_report(opt->out);
          std::fprintf(stderr, "cvarl run: open %s/report.html\n", opt->out.string().c_str());
        }
        return code;
      };
    });
}  // namespace
