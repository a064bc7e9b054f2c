// libFuzzer target: results.json, the file `cvarl report` and `cvarl
// summarize` read from a run directory (report/run_data.h). Every batch that
// loads has its counts within its trials (clean passes within the passes,
// collisions after the pass within the collisions), finite steps >= 0 and
// endings that sum to its trials; its summary (report/seed_summary.h) is
// written without an error.
#include <cmath>

#include "cvarl/report/run_data.h"
#include "cvarl/report/seed_summary.h"
#include "fuzz_support.h"

namespace {

void check_batch(const cvarl::report::Metrics& m) {
  using cvarl::fuzz::check;
  check(m.trials >= 0, "trials >= 0");
  check(m.shoot_success <= m.trials && m.pass_success <= m.trials && m.collisions <= m.trials &&
            m.shooter_still <= m.trials,
        "counts within the trials");
  check(m.clean_pass <= m.pass_success, "clean passes within the passes");
  check(m.collisions_after_pass <= m.collisions, "collisions after the pass within the collisions");
  check(m.shoot_success >= 0 && m.pass_success >= 0 && m.clean_pass >= 0 && m.collisions >= 0 &&
            m.shooter_still >= 0 && m.collisions_after_pass >= 0,
        "counts >= 0");
  check(std::isfinite(m.avg_steps) && m.avg_steps >= 0, "steps finite and >= 0");
  check(m.ball_corner_steps >= 0 && m.ball_corner_steps <= m.ball_wall_steps &&
            m.shooter_wall_steps >= 0,
        "step counts >= 0, the corner's within the wall's");
  check(m.endings.size() == cvarl::report::kEndingKeys.size(), "one ending per key");
  long long sum = 0;
  for (int e : m.endings) sum += e;
  check(sum == m.trials, "endings sum to the trials");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "fuzz.results.json";
  return cvarl::fuzz::run(source, [&] {
    const cvarl::report::Results r =
        cvarl::report::parse_results(cvarl::fuzz::text(data, size), source);
    for (const auto& [name, m] : r.evaluation) check_batch(m);
    if (r.before) check_batch(*r.before);
    if (r.after) check_batch(*r.after);
    for (const auto& [name, m] : r.comparison) check_batch(m);
    // A single run has nothing to disagree with: its summary must not throw.
    const std::string md = cvarl::report::summary_markdown({{"fuzz_run", r}});
    cvarl::fuzz::check(md.rfind("# cvarl summary: 1 runs", 0) == 0, "the summary's title");
  });
}
