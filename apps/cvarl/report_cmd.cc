// `cvarl report DIR`: rebuild the tables, figures, replays and report.html of
// a run directory without re-running it (docs/report.md).
#include <cstdio>
#include <memory>
#include <string>

#include "command.h"
#include "cvarl/report/report.h"

namespace {

struct ReportArgs {
  std::string dir;
  bool no_gif = false;
  int every = 2;
};

cvarl::app::Command kReport(
    "report", "Write tables, figures, GIF replays and report.html for a run directory",
    [](CLI::App& sub) {
      auto args = std::make_shared<ReportArgs>();
      sub.add_option("DIR", args->dir, "Run directory written by `cvarl run`")->required();
      sub.add_flag("--no-gif", args->no_gif, "Skip the animated GIF replays (faster)");
      sub.add_option("--every", args->every, "Draw every n-th step in the GIF replays")
          ->check(CLI::Range(1, 1000))
          ->capture_default_str();
      sub.footer(
          "Writes DIR/table1.md, DIR/table2.md, DIR/figures/*.png|svg, DIR/replays/*.gif and the\n"
          "self-contained DIR/report.html (open it in any browser). Reads only DIR.\n"
          "Example: cvarl report runs/paper && xdg-open runs/paper/report.html");
      return [args] {
        cvarl::report::ReportOptions opt;
        opt.gifs = !args->no_gif;
        opt.gif.every = args->every;
        const auto out = cvarl::report::write_report(args->dir, opt);
        std::fprintf(stderr, "cvarl report: wrote %zu files; open %s\n", out.files.size(),
                     out.html.string().c_str());
        return 0;
      };
    });

}  // namespace
