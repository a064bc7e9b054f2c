#include "cvarl/report/run_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/core/printable.h"
#include "cvarl/experiment/results.h"
#include "cvarl/experiment/rollout.h"

namespace cvarl::report {

namespace fs = std::filesystem;
using nlohmann::json;

// The experiment's own names, so the two cannot drift apart.
const std::vector<std::string> kEndingKeys = [] {
  std::vector<std::string> keys;
  for (int k = 0; k < experiment::kNumEndings; ++k) {
    keys.emplace_back(experiment::ending_name(static_cast<experiment::Ending>(k)));
  }
  return keys;
}();

namespace {

int count(const JsonReader& a, const json& j, const std::string& path, const std::string& key) {
  long long v = a.integer(j, path, key);
  if (v < 0 || v > 1'000'000'000) a.fail(JsonReader::join(path, key), "expected a count >= 0");
  return static_cast<int>(v);
}

Metrics parse_metrics(const JsonReader& a, const json& parent, const std::string& path,
                      const std::string& key) {
  const json& j = a.object(parent, path, key);
  const std::string p = JsonReader::join(path, key);
  Metrics m;
  m.trials = count(a, j, p, "trials");
  m.shoot_success = count(a, j, p, "shoot_success");
  m.pass_success = count(a, j, p, "pass_success");
  m.clean_pass = count(a, j, p, "clean_pass");
  m.collisions = count(a, j, p, "collisions");
  m.avg_steps = a.number(j, p, "avg_steps");
  m.shooter_still = count(a, j, p, "shooter_still");
  m.collisions_after_pass = count(a, j, p, "collisions_after_pass");
  m.shooter_wall_steps = count(a, j, p, "shooter_wall_steps");
  m.ball_wall_steps = count(a, j, p, "ball_wall_steps");
  m.ball_corner_steps = count(a, j, p, "ball_corner_steps");
  // Counts of trials: at most the batch's, or the batch's of a larger count.
  auto at_most = [&](const char* k, long long v, long long limit, const std::string& of) {
    if (v > limit) a.fail(JsonReader::join(p, k), fmt::format("{} trials of {}", v, of));
  };
  const std::string trials = fmt::format("{}", m.trials);
  at_most("shoot_success", m.shoot_success, m.trials, trials);
  at_most("pass_success", m.pass_success, m.trials, trials);
  at_most("collisions", m.collisions, m.trials, trials);
  at_most("shooter_still", m.shooter_still, m.trials, trials);
  at_most("clean_pass", m.clean_pass, m.pass_success,
          fmt::format("{} with a pass", m.pass_success));
  at_most("collisions_after_pass", m.collisions_after_pass, m.collisions,
          fmt::format("{} with a collision", m.collisions));
  if (!(m.avg_steps >= 0)) a.fail(JsonReader::join(p, "avg_steps"), "expected a number >= 0");
  // A count of steps: at most the batch's steps (trials x avg_steps).
  auto within_the_steps = [&](const char* k, long long steps) {
    if (static_cast<double>(steps) > m.avg_steps * m.trials + 0.5) {
      a.fail(JsonReader::join(p, k), fmt::format("{} steps, more than the trials' {}", steps,
                                                 std::llround(m.avg_steps * m.trials)));
    }
  };
  within_the_steps("shooter_wall_steps", m.shooter_wall_steps);
  within_the_steps("ball_wall_steps", m.ball_wall_steps);
  if (m.ball_corner_steps > m.ball_wall_steps) {
    a.fail(JsonReader::join(p, "ball_corner_steps"),
           fmt::format("{} steps, more than the {} at a wall", m.ball_corner_steps,
                       m.ball_wall_steps));
  }
  const json& e = a.object(j, p, "endings");
  const std::string pe = JsonReader::join(p, "endings");
  long long sum = 0;
  for (const std::string& k : kEndingKeys) {
    m.endings.push_back(count(a, e, pe, k));
    sum += m.endings.back();
  }
  if (sum != m.trials) {
    a.fail(pe, fmt::format("the endings sum to {}, not to the {} trials", sum, m.trials));
  }
  return m;
}

Table1Entry parse_table1_row(const JsonReader& a, const json& row, const std::string& p) {
  Table1Entry e;
  e.phase = a.string(row, p, "phase");
  if (e.phase != "simulation" && e.phase != "real") {
    a.fail(JsonReader::join(p, "phase"),
           "expected \"simulation\" or \"real\", got \"" + e.phase + "\"");
  }
  e.observer = a.string(row, p, "observer");
  e.target = a.string(row, p, "target");
  e.l = static_cast<int>(a.integer(row, p, "l"));
  e.n = static_cast<int>(a.integer(row, p, "n"));
  e.log_det_R = a.number(row, p, "log_det_R");
  e.aic = a.number(row, p, "aic");
  e.lag_at_cap = a.boolean(row, p, "lag_at_cap");
  e.order_at_cap = a.boolean(row, p, "order_at_cap");
  const json& cs = a.array(row, p, "candidates");
  for (size_t i = 0; i < cs.size(); ++i) {
    const std::string cp = JsonReader::index(JsonReader::join(p, "candidates"), i);
    OrderCandidate c;
    c.l = static_cast<int>(a.integer(cs[i], cp, "l"));
    c.n = static_cast<int>(a.integer(cs[i], cp, "n"));
    c.log_det_R = a.number(cs[i], cp, "log_det_R");
    c.aic = a.number(cs[i], cp, "aic");
    e.candidates.push_back(c);
  }
  return e;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& f : out) {
    auto b = f.find_first_not_of(" \t");
    auto e = f.find_last_not_of(" \t");
    f = b == std::string::npos ? "" : f.substr(b, e - b + 1);
  }
  return out;
}

double parse_double(const std::string& s, bool& ok) {
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  ok = !s.empty() && end == s.c_str() + s.size() && std::isfinite(v);
  return v;
}

std::vector<double> parse_number_array(const JsonReader& a, const json& parent,
                                       const std::string& path, const std::string& key,
                                       std::size_t min_size) {
  const json& arr = a.array(parent, path, key);
  const std::string p = JsonReader::join(path, key);
  if (arr.size() < min_size)
    a.fail(p, fmt::format("expected at least {} numbers, got {}", min_size, arr.size()));
  std::vector<double> out;
  for (size_t i = 0; i < arr.size(); ++i)
    out.push_back(a.as_number(arr[i], JsonReader::index(p, i)));
  return out;
}

template <typename T, typename F>
std::vector<T> read_dir_files(const fs::path& dir, const std::string& ext, F&& parse) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ext) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<T> out;
  for (const auto& f : files) out.push_back(parse(f));
  return out;
}

// One learner's entry at `at` (results.json restarts.cva[i]): its index and
// score, in the column `turn`.
LearnerScore learner_score(const JsonReader& a, const json& entry, const std::string& at,
                           std::string turn) {
  LearnerScore s;
  s.turn = std::move(turn);
  s.learner = static_cast<int>(a.integer(entry, at, "learner"));
  s.score = a.number(entry, at, "score");
  if (s.learner < 0 || s.learner > 1000) a.fail(JsonReader::join(at, "learner"), "out of range");
  return s;
}

}  // namespace

Results parse_results(const std::string& text, const std::string& source) {
  JsonReader a(source);
  const json root = a.parse(text);
  if (!root.is_object()) a.fail("(top level)", "expected an object");
  const std::string format = a.string(root, "", "format");
  if (format != "cvarl.results") {
    a.fail("format", "expected \"cvarl.results\", got \"" + printable(format) + "\"");
  }
  if (!root.contains("schema_version") && root.contains("version")) {
    const json& v = root["version"];
    a.fail("schema_version",
           fmt::format("missing (the file has 'version' {}, an older schema); this cvarl reads "
                       "schema version {}",
                       v.is_number_integer() ? std::to_string(v.get<long long>()) : v.type_name(),
                       experiment::kResultsSchemaVersion));
  }
  const long long version = a.integer(root, "", "schema_version");
  if (version != experiment::kResultsSchemaVersion) {
    a.fail("schema_version", fmt::format("unsupported schema version {} (this cvarl reads {})",
                                         version, experiment::kResultsSchemaVersion));
  }
  Results r;
  r.seed = static_cast<std::uint64_t>(a.integer(root, "", "seed"));
  const json& t1 = a.array(root, "", "table1");
  for (size_t i = 0; i < t1.size(); ++i) {
    r.table1.push_back(parse_table1_row(a, t1[i], JsonReader::index("table1", i)));
  }
  const json& ev = a.object(root, "", "evaluation");
  a.object(ev, "evaluation", "sim");
  for (const auto& [k, v] : ev.items()) r.evaluation[k] = parse_metrics(a, ev, "evaluation", k);
  if (root.contains("table2") && !root["table2"].is_null()) {
    const json& t2 = a.object(root, "", "table2");
    r.before = parse_metrics(a, t2, "table2", "before");
    r.after = parse_metrics(a, t2, "table2", "after");
    r.transfer = a.string(t2, "table2", "transfer");
  }
  const json& c = a.object(root, "", "comparison");
  r.comparison.emplace_back("cva", parse_metrics(a, c, "comparison", "cva"));
  for (const auto& [k, v] : c.items()) {  // nlohmann objects iterate sorted by key
    if (k != "cva") r.comparison.emplace_back(k, parse_metrics(a, c, "comparison", k));
  }
  if (root.contains("swap") && !root["swap"].is_null()) r.swap = a.object(root, "", "swap");
  if (root.contains("restarts") && root["restarts"].contains("cva")) {
    const json& l = a.array(a.object(root, "", "restarts"), "restarts", "cva");
    for (size_t i = 0; i < l.size(); ++i) {
      const std::string at = JsonReader::index("restarts.cva", i);
      r.learners.push_back(learner_score(a, l[i], at, a.string(l[i], at, "robot")));
    }
  }
  return r;
}

std::vector<CurveSeries> parse_curves_csv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& what) {
    throw InputError(fmt::format("{}:{}: {}", source, lineno, what));
  };
  if (!std::getline(in, line)) {
    lineno = 1;
    fail("empty file, expected the header phase,metric,window_index,trial_end,value");
  }
  lineno = 1;
  const std::vector<std::string> header = split_csv_line(line);
  const std::vector<std::string> want = {"phase", "metric", "window_index", "trial_end", "value"};
  if (header != want) fail("expected the header phase,metric,window_index,trial_end,value");
  std::vector<CurveSeries> out;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    auto f = split_csv_line(line);
    if (f.size() != 5) fail(fmt::format("expected 5 fields, got {}", f.size()));
    bool ok1 = false, ok2 = false;
    const double trial_end = parse_double(f[3], ok1);
    const double value = parse_double(f[4], ok2);
    if (!ok1) fail("trial_end: not a number: '" + f[3] + "'");
    if (!ok2) fail("value: not a number: '" + f[4] + "'");
    if (f[0].empty()) fail("phase: empty");
    auto key = std::make_pair(f[0], f[1]);
    auto it = index.find(key);
    if (it == index.end()) {
      CurveSeries s;
      auto colon = f[0].find(':');
      s.method = colon == std::string::npos ? "cva" : f[0].substr(0, colon);
      s.stage = colon == std::string::npos ? f[0] : f[0].substr(colon + 1);
      s.metric = f[1];
      it = index.emplace(key, out.size()).first;
      out.push_back(std::move(s));
    }
    out[it->second].trial_end.push_back(trial_end);
    out[it->second].value.push_back(value);
  }
  return out;
}

Replay parse_replay(const std::string& text, const std::string& source, const std::string& name) {
  JsonReader a(source);
  const json root = a.parse(text);
  Replay r;
  r.name = name;
  r.world = a.string(root, "", "world");
  if (root.contains("field")) {
    const json& f = a.object(root, "", "field");
    r.field_length = a.number(f, "field", "length");
    r.field_width = a.number(f, "field", "width");
    if (r.field_length <= 0 || r.field_width <= 0) a.fail("field", "length and width must be > 0");
    if (f.contains("corner_fillet")) {
      r.corner_fillet = a.number(f, "field", "corner_fillet");
      if (!(r.corner_fillet >= 0 &&
            r.corner_fillet <= 0.5 * std::min(r.field_length, r.field_width)))
        a.fail("field.corner_fillet", "must be in [0, half the field's length and width]");
    }
  }
  if (root.contains("goal")) r.goal_width = a.number(a.object(root, "", "goal"), "goal", "width");
  if (root.contains("ball_radius")) r.ball_radius = a.number(root, "", "ball_radius");
  const json& robots = a.array(root, "", "robots");
  for (size_t i = 0; i < robots.size(); ++i) {
    const std::string p = JsonReader::index("robots", i);
    ReplayRobot rb;
    rb.name = a.string(robots[i], p, "name");
    rb.role = robots[i].contains("role") ? a.string(robots[i], p, "role") : rb.name;
    if (robots[i].contains("length")) rb.length = a.number(robots[i], p, "length");
    if (robots[i].contains("width")) rb.width = a.number(robots[i], p, "width");
    r.robots.push_back(rb);
  }
  const json& steps = a.array(root, "", "steps");
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string p = JsonReader::index("steps", i);
    ReplayStep s;
    s.t = static_cast<int>(a.integer(steps[i], p, "t"));
    const json& rs = a.array(steps[i], p, "robots");
    if (rs.size() != r.robots.size()) {
      a.fail(p + ".robots",
             fmt::format("expected {} poses (one per robot), got {}", r.robots.size(), rs.size()));
    }
    for (size_t k = 0; k < rs.size(); ++k) {
      const std::string rp = JsonReader::index(p + ".robots", k);
      if (!rs[k].is_array() || rs[k].size() != 3) a.fail(rp, "expected [x, y, theta]");
      s.robots.push_back({a.as_number(rs[k][0], rp + "[0]"), a.as_number(rs[k][1], rp + "[1]"),
                          a.as_number(rs[k][2], rp + "[2]")});
    }
    auto ball = parse_number_array(a, steps[i], p, "ball", 2);
    s.ball_x = ball[0];
    s.ball_y = ball[1];
    if (steps[i].contains("events")) {
      const json& ev = a.array(steps[i], p, "events");
      for (size_t k = 0; k < ev.size(); ++k) {
        if (!ev[k].is_string()) a.fail(JsonReader::index(p + ".events", k), "expected a string");
        s.events.push_back(ev[k].get<std::string>());
      }
    }
    r.steps.push_back(std::move(s));
  }
  return r;
}

CameraTrial parse_frame_index(const std::string& text, const fs::path& index_file,
                              const std::string& name) {
  JsonReader a(index_file.string());
  const json root = a.parse(text);
  if (!root.is_array()) a.fail("(top level)", "expected an array of frames");
  CameraTrial trial;
  trial.name = name;
  for (size_t i = 0; i < root.size(); ++i) {
    const std::string p = JsonReader::index("", i);
    CameraFrame f;
    f.t = static_cast<int>(a.integer(root[i], p, "t"));
    f.robot = a.string(root[i], p, "robot");
    f.image = index_file.parent_path() / a.string(root[i], p, "image");
    if (root[i].contains("targets")) {
      const json& ts = a.array(root[i], p, "targets");
      for (size_t k = 0; k < ts.size(); ++k) {
        const std::string tp = JsonReader::index(p + ".targets", k);
        FrameTarget t;
        t.kind = a.string(ts[k], tp, "kind");
        t.visible = a.boolean(ts[k], tp, "visible");
        const std::size_t need = t.kind == "ball"    ? 4
                                 : t.kind == "goal"  ? 11
                                 : t.kind == "robot" ? 5
                                                     : 0;
        if (need == 0) a.fail(tp + ".kind", "expected ball, goal or robot, got \"" + t.kind + "\"");
        t.features = parse_number_array(a, ts[k], tp, "features", t.visible ? need : 0);
        f.targets.push_back(std::move(t));
      }
    }
    trial.frames.push_back(std::move(f));
  }
  return trial;
}

Results load_results(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir.string() + ": not a run directory (no such directory)");
  const fs::path results = dir / "results.json";
  if (!fs::exists(results, ec))
    throw InputError(results.string() + ": no such file (is this a run directory?)");
  return parse_results(read_text_file(results), results.string());
}

RunData load_run(const fs::path& dir) {
  std::error_code ec;
  RunData d;
  d.dir = dir;
  d.results = load_results(dir);
  const fs::path curves = dir / "curves.csv";
  if (fs::exists(curves, ec)) d.curves = parse_curves_csv(read_text_file(curves), curves.string());
  d.replays = read_dir_files<Replay>(dir / "replays", ".json", [](const fs::path& f) {
    return parse_replay(read_text_file(f), f.string(), f.stem().string());
  });
  if (fs::is_directory(dir / "frames", ec)) {
    std::vector<fs::path> subs;
    for (const auto& e : fs::directory_iterator(dir / "frames")) {
      if (e.is_directory() && fs::exists(e.path() / "index.json")) subs.push_back(e.path());
    }
    std::sort(subs.begin(), subs.end());
    for (const auto& s : subs) {
      const fs::path idx = s / "index.json";
      d.cameras.push_back(parse_frame_index(read_text_file(idx), idx, s.filename().string()));
    }
  }
  if (fs::exists(dir / "config.toml", ec)) d.config_toml = read_text_file(dir / "config.toml");
  const fs::path prov = dir / "provenance.json";
  if (fs::exists(prov, ec)) d.provenance = JsonReader(prov.string()).parse(read_text_file(prov));
  return d;
}

}  // namespace cvarl::report
