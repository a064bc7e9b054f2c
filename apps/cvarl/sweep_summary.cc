#include "sweep_summary.h"

#include <fmt/format.h>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/report/html_report.h"
#include "cvarl/report/seed_summary.h"
#include "sweep_engines.h"

namespace cvarl::app::sweep {

namespace fs = std::filesystem;

namespace {

// One heading level down, to sit under the sweep's own headings.
std::string demoted(const std::string& md) {
  std::string o;
  size_t start = 0;
  while (start < md.size()) {
    size_t end = md.find('\n', start);
    end = end == std::string::npos ? md.size() : end + 1;
    if (md[start] == '#') o += '#';
    o.append(md, start, end - start);
    start = end;
  }
  return o;
}

}  // namespace

std::string sweep_summary(const fs::path& dir, const Manifest& m) {
  Manifest now = m;
  refresh_states(dir, now);
  const size_t done = count_state(now, "done");
  if (done != now.tasks.size()) {
    std::string first;
    for (const TaskEntry& t : now.tasks) {
      if (t.state != "done") {
        first = t.dir + " is " + t.state;
        break;
      }
    }
    throw InputError(
        fmt::format("{}: {} of {} tasks are not finished ({}); see cvarl sweep --status",
                    dir.string(), now.tasks.size() - done, now.tasks.size(), first));
  }
  std::vector<std::vector<fs::path>> dirs(now.points.size());
  for (const TaskEntry& t : now.tasks) dirs[t.point].push_back(dir / t.dir);
  if (now.points.size() == 1) {
    return report::summary_markdown(report::load_summary_runs(dirs[0]));
  }
  const std::string config = now.plan.value("config", std::string());
  std::string o = fmt::format(
      "# cvarl sweep: {} grid points x {} seeds of {}\n\nEach point: means over its seeds ± the "
      "standard error of the mean; each point after the first, paired by seed against the first "
      "({}).\n",
      now.points.size(), dirs[0].size(), config, now.points[0].label);
  const auto reference = report::load_summary_runs(dirs[0]);
  for (size_t p = 0; p < now.points.size(); ++p) {
    const auto runs = p == 0 ? reference : report::load_summary_runs(dirs[p]);
    o += fmt::format("\n## {}{}\n\n", now.points[p].label, p == 0 ? " (the reference)" : "");
    std::string md =
        report::summary_markdown(runs, p == 0 ? std::vector<report::SummaryRun>{} : reference);
    // Its own title line gives way to the point's heading.
    md = md.substr(md.find('\n') + 1);
    while (!md.empty() && md.front() == '\n') md.erase(0, 1);
    o += demoted(md);
  }
  return o;
}

fs::path write_sweep_summary(const fs::path& dir, const Manifest& m) {
  const fs::path file = dir / "summary.md";
  const std::string md = sweep_summary(dir, m);
  // The report form first: summary.md, the sweep's finished mark for a
  // reader, is written last.
  write_file_atomic(dir / "summary.html", report::markdown_page("cvarl sweep summary", md));
  write_file_atomic(file, md);
  return file;
}

}  // namespace cvarl::app::sweep
