#include "cvarl/report/seed_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "cvarl/core/error.h"
#include "cvarl/report/paper.h"

namespace cvarl::report {

namespace fs = std::filesystem;

MeanSe mean_se(const std::vector<double>& v) {
  MeanSe m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  double sum = 0;
  for (double x : v) sum += x;
  m.mean = sum / m.n;
  if (m.n < 2) return m;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.se = std::sqrt(ss / (m.n - 1)) / std::sqrt(static_cast<double>(m.n));
  return m;
}

namespace {

bool has_real(const SummaryRun& r) { return r.results.before && r.results.after; }

const Metrics* sim_eval(const SummaryRun& r) {
  const auto it = r.results.evaluation.find("sim");
  return it == r.results.evaluation.end() ? nullptr : &it->second;
}

// One batch of a run (the simulation's evaluation, or Table 2's columns),
// and one figure of a batch.
using Batch = const Metrics* (*)(const SummaryRun&);
using Value = double (*)(const Metrics&);

const Metrics* before_batch(const SummaryRun& r) {
  return r.results.before ? &*r.results.before : nullptr;
}
const Metrics* after_batch(const SummaryRun& r) {
  return r.results.after ? &*r.results.after : nullptr;
}
constexpr Batch kBefore = before_batch, kAfter = after_batch, kSim = sim_eval;

void check_trials(const std::vector<SummaryRun>& runs, Batch batch, const char* name) {
  const Metrics* first = batch(runs.front());
  for (const SummaryRun& r : runs) {
    const Metrics* m = batch(r);
    if ((m == nullptr) != (first == nullptr) || (m && m->trials != first->trials)) {
      throw InputError(
          fmt::format("{}: its {} batch has {} trials, {}'s {}; summarize runs of one protocol",
                      r.dir.string(), name, m ? std::to_string(m->trials) : "no",
                      runs.front().dir.string(), first ? std::to_string(first->trials) : "none"));
    }
  }
}

std::string pm(const MeanSe& m) { return fmt::format("{:.1f} ± {:.1f}", m.mean, m.se); }

std::string signed_pm(const MeanSe& m) { return fmt::format("{:+.1f} ± {:.1f}", m.mean, m.se); }

MeanSe over(const std::vector<SummaryRun>& runs, Batch batch, Value value) {
  std::vector<double> v;
  for (const SummaryRun& r : runs) v.push_back(value(*batch(r)));
  return mean_se(v);
}

double shots(const Metrics& m) { return m.shoot_success; }
double passes(const Metrics& m) { return m.pass_success; }
double clean_passes(const Metrics& m) { return m.clean_pass; }
double collisions(const Metrics& m) { return m.collisions; }
double steps(const Metrics& m) { return m.avg_steps; }

std::string seeds_text(const std::vector<SummaryRun>& runs) {
  std::vector<std::uint64_t> s;
  for (const SummaryRun& r : runs) s.push_back(r.results.seed);
  std::sort(s.begin(), s.end());
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    // Runs of consecutive seeds as ranges: 1-16, 20.
    size_t j = i;
    while (j + 1 < s.size() && s[j + 1] == s[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += j > i + 1 ? fmt::format("{}-{}", s[i], s[j])
                     : (j == i + 1 ? fmt::format("{}, {}", s[i], s[j]) : std::to_string(s[i]));
    i = j;
  }
  return out;
}

void write_real(std::string& o, const std::vector<SummaryRun>& runs) {
  const Metrics pb = paper_table2_before(), pa = paper_table2_after();
  const int tb = runs.front().results.before->trials, ta = runs.front().results.after->trials;
  o += fmt::format("## Table 2 (before: {} trials, after: {})\n\n", tb, ta);
  o += "| | before | after | paper before / 100 | paper after / 50 |\n|---|---|---|---|---|\n";
  // The paper's columns: its value, or "-" where it counts nothing (clean passes).
  const struct {
    const char* label;
    Value value;
    bool in_paper;
  } rows[] = {{"success of shooting", shots, true},
              {"success of passing", passes, true},
              {"clean passes", clean_passes, false},
              {"number of collisions", collisions, true},
              {"average steps", steps, true}};
  for (const auto& row : rows) {
    const std::string paper_before = row.in_paper ? fmt::format("{:g}", row.value(pb)) : "-";
    const std::string paper_after = row.in_paper ? fmt::format("{:g}", row.value(pa)) : "-";
    o += fmt::format("| {} | {} | {} | {} | {} |\n", row.label, pm(over(runs, kBefore, row.value)),
                     pm(over(runs, kAfter, row.value)), paper_before, paper_after);
  }
  auto rate = [&](Batch b, Value f) {
    return 100.0 * over(runs, b, f).mean / b(runs.front())->trials;
  };
  if (tb > 0 && ta > 0) {
    o += fmt::format(
        "\nAfter against before, per trial: shooting {:.1f} % against {:.1f} %, passing {:.1f} % "
        "against {:.1f} %, clean passes {:.1f} % against {:.1f} %, collisions {:.1f} % against "
        "{:.1f} %.\n",
        rate(kAfter, shots), rate(kBefore, shots), rate(kAfter, passes), rate(kBefore, passes),
        rate(kAfter, clean_passes), rate(kBefore, clean_passes), rate(kAfter, collisions),
        rate(kBefore, collisions));
  }
  for (const auto& [name, batch] : {std::pair{"before", kBefore}, std::pair{"after", kAfter}}) {
    std::vector<long long> sum(kEndingKeys.size(), 0);
    for (const SummaryRun& r : runs) {
      const Metrics& m = *batch(r);
      for (size_t k = 0; k < sum.size() && k < m.endings.size(); ++k) sum[k] += m.endings[k];
    }
    std::string parts;
    for (size_t k = 0; k < sum.size(); ++k)
      parts += fmt::format("{}{} {}", k ? ", " : "", kEndingKeys[k], sum[k]);
    o += fmt::format("How the {} trials ended, summed over the runs: {}.\n", name, parts);
  }
}

void write_per_run(std::string& o, const std::vector<SummaryRun>& runs, bool real) {
  o += "\n## Per run\n\n";
  o += real ? "| seed | run | before: shots, passes, clean passes, collisions | after: shots, "
              "passes, clean passes, collisions, steps | simulation: shots, collisions "
              "|\n|---|---|---|---|---|\n"
            : "| seed | run | simulation: shots, passes, clean passes, collisions, steps "
              "|\n|---|---|---|\n";
  std::vector<const SummaryRun*> sorted;
  for (const SummaryRun& r : runs) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const SummaryRun* a, const SummaryRun* b) {
    return a->results.seed < b->results.seed;
  });
  for (const SummaryRun* r : sorted) {
    const Metrics* s = sim_eval(*r);
    const std::string sim = s ? fmt::format("{}, {}", s->shoot_success, s->collisions) : "-";
    if (real) {
      const Metrics &b = *r->results.before, &a = *r->results.after;
      o += fmt::format("| {} | {} | {}, {}, {}, {} | {}, {}, {}, {}, {:.0f} | {} |\n",
                       r->results.seed, r->dir.filename().string(), b.shoot_success, b.pass_success,
                       b.clean_pass, b.collisions, a.shoot_success, a.pass_success, a.clean_pass,
                       a.collisions, a.avg_steps, sim);
    } else {
      o += fmt::format("| {} | {} | {} |\n", r->results.seed, r->dir.filename().string(),
                       s ? fmt::format("{}, {}, {}, {}, {:.0f}", s->shoot_success, s->pass_success,
                                       s->clean_pass, s->collisions, s->avg_steps)
                         : "-");
    }
  }
}

void write_paired(std::string& o, const std::vector<SummaryRun>& runs,
                  const std::vector<SummaryRun>& against, bool real) {
  std::map<std::uint64_t, const SummaryRun*> by_seed;
  for (const SummaryRun& r : against) by_seed[r.results.seed] = &r;
  std::vector<std::pair<const SummaryRun*, const SummaryRun*>> pairs;
  for (const SummaryRun& r : runs) {
    const auto it = by_seed.find(r.results.seed);
    if (it != by_seed.end()) pairs.emplace_back(&r, it->second);
  }
  if (pairs.empty())
    throw InputError(fmt::format("{}: --against shares no seed with the runs summarized",
                                 against.front().dir.string()));
  if (real != has_real(against.front()))
    throw InputError(fmt::format("{}: --against {} real-environment results and the runs {}",
                                 against.front().dir.string(), real ? "has no" : "has",
                                 real ? "do" : "do not"));
  std::vector<SummaryRun> mine, theirs;
  for (const auto& [a, b] : pairs) {
    mine.push_back(*a);
    theirs.push_back(*b);
  }
  o += fmt::format("\n## Paired by seed against {} runs ({} seeds in common: {})\n\n",
                   against.size(), pairs.size(), seeds_text(mine));
  o += "| | these runs | against | difference |\n|---|---|---|---|\n";
  auto row = [&](const std::string& name, Batch batch, Value f) {
    std::vector<double> d;
    for (size_t i = 0; i < mine.size(); ++i) d.push_back(f(*batch(mine[i])) - f(*batch(theirs[i])));
    o += fmt::format("| {} | {:.1f} | {:.1f} | {} |\n", name, over(mine, batch, f).mean,
                     over(theirs, batch, f).mean, signed_pm(mean_se(d)));
  };
  if (real) {
    row("after: shots", kAfter, shots);
    row("after: passes", kAfter, passes);
    row("after: clean passes", kAfter, clean_passes);
    row("after: collisions", kAfter, collisions);
    row("after: steps", kAfter, steps);
    row("before: shots", kBefore, shots);
    row("before: passes", kBefore, passes);
    row("before: clean passes", kBefore, clean_passes);
    row("before: collisions", kBefore, collisions);
  }
  if (sim_eval(mine.front()) && sim_eval(theirs.front())) {
    row("simulation: shots", kSim, shots);
    row("simulation: collisions", kSim, collisions);
  }
}

}  // namespace

std::vector<SummaryRun> load_summary_runs(const std::vector<fs::path>& dirs) {
  std::vector<SummaryRun> runs;
  std::set<std::uint64_t> seeds;
  for (const fs::path& dir : dirs) {
    SummaryRun r{dir, load_results(dir)};
    if (!seeds.insert(r.results.seed).second)
      throw InputError(fmt::format("{}: seed {} appears twice; summarize one run per seed",
                                   dir.string(), r.results.seed));
    runs.push_back(std::move(r));
  }
  if (runs.empty()) throw InputError("summarize: no run directories given");
  for (const SummaryRun& r : runs) {
    if (has_real(r) != has_real(runs.front()))
      throw InputError(fmt::format("{}: {} real-environment results (table2) and {} {}",
                                   r.dir.string(), has_real(r) ? "has" : "has no",
                                   runs.front().dir.string(),
                                   has_real(runs.front()) ? "has" : "has none"));
  }
  check_trials(runs, kSim, "simulation evaluation");
  check_trials(runs, kBefore, "before");
  check_trials(runs, kAfter, "after");
  return runs;
}

std::string summary_markdown(const std::vector<SummaryRun>& runs,
                             const std::vector<SummaryRun>& against) {
  if (runs.empty()) throw InputError("summarize: no run directories given");
  const bool real = has_real(runs.front());
  std::string o = fmt::format(
      "# cvarl summary: {} runs, seeds {}\n\nMeans over the runs ± the standard error of the mean "
      "(the runs' standard deviation / sqrt(runs)).\n\n",
      runs.size(), seeds_text(runs));
  if (real) write_real(o, runs);
  if (const Metrics* s = sim_eval(runs.front())) {
    o += fmt::format(
        "\nThe simulation's evaluation ({} trials): shooting {}, passing {}, clean passes {}, "
        "collisions {}, steps {}.\n",
        s->trials, pm(over(runs, kSim, shots)), pm(over(runs, kSim, passes)),
        pm(over(runs, kSim, clean_passes)), pm(over(runs, kSim, collisions)),
        pm(over(runs, kSim, steps)));
  }
  write_per_run(o, runs, real);
  if (!against.empty()) write_paired(o, runs, against, real);
  return o;
}

}  // namespace cvarl::report
