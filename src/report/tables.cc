#include "cvarl/report/tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cvarl/experiment/rollout.h"
#include "cvarl/report/paper.h"
#include "report/text_util.h"

namespace cvarl::report {

namespace {

constexpr const char* kDash = "-";

std::string num(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s == "-0" || s == "-0.0" || s == "-0.00") s.erase(0, 1);
  return s;
}

std::string phase_title(const std::string& phase) {
  return phase == "simulation" ? "computer simulation"
         : phase == "real"     ? "real experiments"
                               : phase;
}

// Rows of one phase: cvarl's rows in their order, then the paper's rows
// cvarl lacks. The observer is written on its first row only, as in the paper.
TextTable table1_phase(const Results& r, const std::string& phase) {
  TextTable t;
  t.title = phase_title(phase);
  t.header = {"observer", "target",         "l",   "l (paper)",  "n", "n (paper)",
              "log|R|",   "log|R| (paper)", "AIC", "AIC (paper)"};
  struct Pair {
    std::string observer, target;
    const Table1Entry* ours = nullptr;
    const PaperTable1Row* paper = nullptr;
  };
  std::vector<Pair> pairs;
  for (const auto& e : r.table1) {
    if (e.phase == phase) pairs.push_back({e.observer, e.target, &e, nullptr});
  }
  bool any_ours = !pairs.empty();
  for (const auto& p : paper_table1()) {
    if (p.phase != phase) continue;
    bool found = false;
    for (auto& q : pairs) {
      if (q.observer == p.observer && q.target == p.target && q.paper == nullptr) {
        q.paper = &p;
        found = true;
        break;
      }
    }
    if (!found) pairs.push_back({p.observer, p.target, nullptr, &p});
  }
  // Group by observer, keeping the order in which observers first appear.
  std::vector<std::string> observers;
  for (const auto& p : pairs) {
    if (std::find(observers.begin(), observers.end(), p.observer) == observers.end()) {
      observers.push_back(p.observer);
    }
  }
  for (const auto& obs : observers) {
    bool first = true;
    for (const auto& p : pairs) {
      if (p.observer != obs) continue;
      auto ours = [&](const std::function<std::string(const Table1Entry&)>& f) {
        return p.ours ? f(*p.ours) : std::string(kDash);
      };
      auto paper = [&](const std::function<std::string(const PaperTable1Row&)>& f) {
        return p.paper ? f(*p.paper) : std::string(kDash);
      };
      t.rows.push_back({first ? p.observer : "", p.target,
                        ours([](const Table1Entry& e) {
                          return std::to_string(e.l) + (e.lag_at_cap ? "*" : "");
                        }),
                        paper([](const PaperTable1Row& e) { return std::to_string(e.l); }),
                        ours([](const Table1Entry& e) {
                          return std::to_string(e.n) + (e.order_at_cap ? "*" : "");
                        }),
                        paper([](const PaperTable1Row& e) { return std::to_string(e.n); }),
                        ours([](const Table1Entry& e) { return num(e.log_det_R, 2); }),
                        paper([](const PaperTable1Row& e) { return num(e.log_det_R, 2); }),
                        ours([](const Table1Entry& e) { return num(e.aic, 0); }),
                        paper([](const PaperTable1Row& e) { return num(e.aic, 0); })});
      first = false;
    }
  }
  if (!any_ours) {
    t.note =
        phase == "real"
            ? "No real-environment results in this run (the real world did not run); "
              "only the paper's values are shown."
            : "No " + phase_title(phase) + " rows in this run; only the paper's values are shown.";
  }
  return t;
}

std::vector<std::string> metrics_cells(const Metrics& m) {
  return {std::to_string(m.trials),
          fmt::format("{} ({}%)", fraction(m.shoot_success, m.trials),
                      m.trials ? num(100.0 * m.shoot_success / m.trials, 0) : "-"),
          fmt::format("{} ({}%)", fraction(m.pass_success, m.trials),
                      m.trials ? num(100.0 * m.pass_success / m.trials, 0) : "-"),
          fmt::format("{} ({}%)", fraction(m.clean_pass, m.trials),
                      m.trials ? num(100.0 * m.clean_pass / m.trials, 0) : "-"),
          fraction(m.collisions, m.trials),
          num(m.avg_steps, 1)};
}

const std::vector<std::string> kMetricsHeader = {
    "trials",       "success of shooting",  "success of passing",
    "clean passes", "number of collisions", "average steps"};

// Flattens nested objects into "a.b" -> number-or-text cells.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (j.is_number_integer()) {
    out.emplace_back(prefix, std::to_string(j.get<long long>()));
  } else if (j.is_number()) {
    out.emplace_back(prefix, num(j.get<double>(), 3));
  } else if (j.is_string()) {
    out.emplace_back(prefix, j.get<std::string>());
  } else {
    out.emplace_back(prefix, j.dump());
  }
}

TextTable swap_table(const nlohmann::json& swap) {
  TextTable t;
  t.title = "Local predictive models swapped between the robots";
  t.note = "The paper reports that swapped models give large prediction errors on both sides.";
  std::vector<std::string> columns;
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> rows;
  for (const auto& [name, value] : swap.items()) {
    std::vector<std::pair<std::string, std::string>> cells;
    flatten(value, "", cells);
    for (const auto& [k, v] : cells) {
      if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
    }
    rows.emplace_back(name, std::move(cells));
  }
  t.header = {"case"};
  for (const auto& c : columns) t.header.push_back(c.empty() ? "value" : c);
  for (const auto& [name, cells] : rows) {
    std::vector<std::string> row = {name};
    for (const auto& c : columns) {
      std::string v = kDash;
      for (const auto& [k, val] : cells) {
        if (k == c) v = val;
      }
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::string fraction(int k, int n) { return fmt::format("{}/{}", k, n); }

namespace {

// The CVA learners of every turn ([schedule] restarts): a row per learner,
// a column per turn in the order the turns ran, each cell the learner's
// score there, the first best of a column marked.
TextTable learners_table(const std::vector<LearnerScore>& learners) {
  std::vector<std::string> turns;
  int rows = 0;
  for (const auto& l : learners) {
    if (std::find(turns.begin(), turns.end(), l.turn) == turns.end()) turns.push_back(l.turn);
    rows = std::max(rows, l.learner + 1);
  }
  std::vector<std::vector<std::string>> cells(static_cast<size_t>(rows),
                                              std::vector<std::string>(turns.size(), kDash));
  for (size_t c = 0; c < turns.size(); ++c) {
    const LearnerScore* best = nullptr;
    for (const auto& l : learners) {
      if (l.turn != turns[c]) continue;
      cells[static_cast<size_t>(l.learner)][c] = num(l.score, 1);
      if (best == nullptr || l.score > best->score) best = &l;
    }
    cells[static_cast<size_t>(best->learner)][c] += " *";
  }
  TextTable t;
  t.title = "The CVA robots' learners (restarts)";
  t.note =
      "Each turn is learned by every learner from the same untrained agent; a score is the "
      "learner's successes in its greedy validation minus the collision weight per trial with a "
      "collision. * marks each column's best: the learner that went on, except that "
      "shooter_final (the shooter's learners validated again after the passer's second turn) "
      "chooses by the sum of both shooter columns.";
  t.header = {"learner"};
  t.header.insert(t.header.end(), turns.begin(), turns.end());
  for (int k = 0; k < rows; ++k) {
    std::vector<std::string> row = {std::to_string(k)};
    row.insert(row.end(), cells[static_cast<size_t>(k)].begin(),
               cells[static_cast<size_t>(k)].end());
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

TableDoc table1_doc(const Results& r) {
  TableDoc d;
  d.heading = "Table 1: The estimated dimension";
  d.intro = fmt::format(
      "History length l, state order n (chosen by AIC), log|R| (log-determinant of the "
      "prediction-error covariance) and AIC of each local predictive model, cvarl (seed {}) "
      "beside the paper.",
      r.seed);
  d.tables.push_back(table1_phase(r, "simulation"));
  d.tables.push_back(table1_phase(r, "real"));
  return d;
}

namespace {

// What "after learning" means under the run's [learn] transfer rule
// (docs/learning.md, "Carrying values to a new quantisation").
std::string after_learning_meaning(const std::string& rule) {
  if (rule == "keep") {
    return "after re-learning in the real environment on the state of the simulation's models "
           "(transfer = \"keep\"; the models re-identified on the real data give Table 1's real "
           "rows and the swap check)";
  }
  if (rule == "mode") {
    return "after re-identification and re-learning in the real environment, on the re-identified "
           "models' state (transfer = \"mode\": each new cell's values from the simulation's "
           "cells, the one most of its samples come from)";
  }
  return "after re-identification and re-learning in the real environment";
}

}  // namespace

TableDoc table2_doc(const Results& r) {
  TableDoc d;
  d.heading = "Table 2: Performance result in real experiments";
  d.intro =
      "Counts over the trials of each batch: before learning = the simulation's policy "
      "transferred with 20 % random actions; after learning = " +
      after_learning_meaning(r.transfer) +
      ". Success of passing counts the trials in which a ball last touched by the passer came "
      "within reach of the shooter, as the paper's; clean passes counts those in which such a "
      "ball reached the shooter inside its camera's field of view without touching a wall on "
      "the way (docs/protocol.md, \"Passes\"); the paper has no such row.";
  TextTable t;
  t.title = "real experiments";
  t.header = {"", "before learning", "before (paper)", "after learning", "after (paper)"};
  const Metrics pb = paper_table2_before(), pa = paper_table2_after();
  auto cell = [&](const std::optional<Metrics>& m,
                  const std::function<std::string(const Metrics&)>& f) {
    return m ? f(*m) : std::string(kDash);
  };
  using F = std::function<std::string(const Metrics&)>;
  struct Line {
    std::string label;
    F value;
    bool in_paper;  // the paper counts it
  };
  const std::vector<Line> lines = {
      {"success of shooting", [](const Metrics& m) { return fraction(m.shoot_success, m.trials); },
       true},
      {"success of passing", [](const Metrics& m) { return fraction(m.pass_success, m.trials); },
       true},
      {"clean passes", [](const Metrics& m) { return fraction(m.clean_pass, m.trials); }, false},
      {"number of collisions", [](const Metrics& m) { return fraction(m.collisions, m.trials); },
       true},
      {"average steps", [](const Metrics& m) { return num(m.avg_steps, 0); }, true},
  };
  for (const auto& [label, f, in_paper] : lines) {
    t.rows.push_back({label, cell(r.before, f), in_paper ? f(pb) : std::string(kDash),
                      cell(r.after, f), in_paper ? f(pa) : std::string(kDash)});
  }
  if (!r.before) {
    t.note =
        "No real-environment results in this run (the real world did not run); "
        "only the paper's values are shown.";
  }
  d.tables.push_back(std::move(t));

  if (!r.evaluation.empty()) {
    TextTable e;
    e.title = "Evaluation of the learned policies";
    e.header = {"world"};
    e.header.insert(e.header.end(), kMetricsHeader.begin(), kMetricsHeader.end());
    std::vector<std::pair<std::string, Metrics>> worlds(r.evaluation.begin(), r.evaluation.end());
    std::stable_partition(worlds.begin(), worlds.end(),
                          [](const auto& w) { return w.first == "sim"; });
    for (const auto& [world, m] : worlds) {
      std::vector<std::string> row = {world == "sim" ? "simulation" : world};
      auto c = metrics_cells(m);
      row.insert(row.end(), c.begin(), c.end());
      e.rows.push_back(std::move(row));
    }
    d.tables.push_back(std::move(e));
  }
  // How the trials ended.
  std::vector<std::pair<std::string, const Metrics*>> batches;
  if (auto it = r.evaluation.find("sim"); it != r.evaluation.end()) {
    batches.emplace_back("simulation", &it->second);
  }
  if (r.before) batches.emplace_back("real, before learning", &*r.before);
  if (r.after) batches.emplace_back("real, after learning", &*r.after);
  if (!batches.empty()) {
    TextTable e;
    e.title = "How the trials ended";
    e.note =
        "Each trial counts once, in the first column that applies: a goal; the ball called out; "
        "the ball outside the walls at the step limit; no pass; a pass and no shooter touching "
        "the ball after it; a pass, a shooter touching the ball after it, and no goal. The last "
        "column counts the trials, whatever their ending, in which a shooter stood still (within "
        "3 cm) for 100 steps after the pass: in the real world, pressed against a wall. "
        "\"Shooter at a wall\" is the share of all the batch's steps in which a shooter was "
        "pressed against a wall. \"Collisions after the pass\" counts the trials with a "
        "collision between robots after the pass, of all those with a collision. " +
        fmt::format(
            "\"Ball at a wall / in a corner\" is the share of the steps with the ball's centre "
            "within {:g} m of a wall, and of two walls.",
            experiment::kBallWallMargin);
    e.header = {"batch",
                "trials",
                "goal",
                "ball out",
                "ball over a wall",
                "no pass",
                "pass, ball untouched",
                "pass, touched, no goal",
                "shooter still 100 steps",
                "shooter at a wall",
                "collisions after the pass",
                "ball at a wall / in a corner"};
    for (const auto& [label, m] : batches) {
      std::vector<std::string> row = {label, std::to_string(m->trials)};
      for (int n : m->endings) row.push_back(std::to_string(n));
      row.push_back(std::to_string(m->shooter_still));
      const double steps = m->avg_steps * m->trials;
      row.push_back(
          steps > 0
              ? fmt::format("{:.0f} %", 100.0 * static_cast<double>(m->shooter_wall_steps) / steps)
              : kDash);
      row.push_back(fmt::format("{} of {}", m->collisions_after_pass, m->collisions));
      row.push_back(steps > 0
                        ? fmt::format("{:.0f} % / {:.0f} %",
                                      100.0 * static_cast<double>(m->ball_wall_steps) / steps,
                                      100.0 * static_cast<double>(m->ball_corner_steps) / steps)
                        : kDash);
      e.rows.push_back(std::move(row));
    }
    d.tables.push_back(std::move(e));
  }
  if (!r.comparison.empty()) {
    TextTable c;
    c.title = "State representations compared in the simulation";
    c.note =
        "cva = the CVA local predictive models (the paper's method); the others are baselines.";
    c.header = {"method"};
    c.header.insert(c.header.end(), kMetricsHeader.begin(), kMetricsHeader.end());
    for (const auto& [method, m] : r.comparison) {
      std::vector<std::string> row = {method};
      auto cells = metrics_cells(m);
      row.insert(row.end(), cells.begin(), cells.end());
      c.rows.push_back(std::move(row));
    }
    d.tables.push_back(std::move(c));
  }
  if (!r.learners.empty()) d.tables.push_back(learners_table(r.learners));
  if (r.swap.is_object() && !r.swap.empty()) d.tables.push_back(swap_table(r.swap));
  return d;
}

namespace {
// Names (the first column, Table 1's target) read left; numbers right.
bool left_aligned(const TextTable& t, std::size_t column) {
  return column == 0 || (column < t.header.size() && t.header[column] == "target");
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}
}  // namespace

std::string to_markdown(const TableDoc& doc) {
  std::string out = "# " + doc.heading + "\n\n";
  if (!doc.intro.empty()) out += doc.intro + "\n\n";
  for (const auto& t : doc.tables) {
    out += "## " + t.title + "\n\n";
    if (!t.note.empty()) out += t.note + "\n\n";
    out += "|";
    for (const auto& h : t.header) {
      out += ' ';
      out += md_cell(h);
      out += " |";
    }
    out += "\n|";
    for (size_t i = 0; i < t.header.size(); ++i) out += left_aligned(t, i) ? " --- |" : " ---: |";
    out += "\n";
    for (const auto& row : t.rows) {
      out += "|";
      for (const auto& c : row) {
        out += ' ';
        out += md_cell(c);
        out += " |";
      }
      out += "\n";
    }
    out += "\n";
  }
  return out;
}

namespace {
std::string cell_open(const char* tag, const TextTable& t, std::size_t i) {
  const bool paper = i < t.header.size() && t.header[i].find("(paper)") != std::string::npos;
  std::string classes = paper ? "paper" : "";
  if (left_aligned(t, i)) classes += classes.empty() ? "l" : " l";
  return classes.empty() ? fmt::format("<{}>", tag)
                         : fmt::format("<{} class=\"{}\">", tag, classes);
}
}  // namespace

std::string to_html(const TableDoc& doc) {
  using internal::html_escape;
  std::string out = "<h2>" + html_escape(doc.heading) + "</h2>\n";
  if (!doc.intro.empty()) out += "<p>" + html_escape(doc.intro) + "</p>\n";
  for (const auto& t : doc.tables) {
    out += "<h3>" + html_escape(t.title) + "</h3>\n";
    if (!t.note.empty()) out += "<p class=\"note\">" + html_escape(t.note) + "</p>\n";
    out += "<table>\n<thead><tr>";
    for (std::size_t i = 0; i < t.header.size(); ++i) {
      out += cell_open("th", t, i);
      out += html_escape(t.header[i]) + "</th>";
    }
    out += "</tr></thead>\n<tbody>\n";
    for (const auto& row : t.rows) {
      out += "<tr>";
      for (size_t i = 0; i < row.size(); ++i) {
        out += cell_open("td", t, i);
        out += html_escape(row[i]) + "</td>";
      }
      out += "</tr>\n";
    }
    out += "</tbody>\n</table>\n";
  }
  return out;
}

}  // namespace cvarl::report
