#include "sweep_manifest.h"

#include <fmt/format.h>

#include <system_error>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "sweep_engines.h"

namespace cvarl::app::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json settings_json(const std::vector<Setting>& v) {
  json a = json::array();
  for (const Setting& s : v) a.push_back({{"key", s.key}, {"value", s.value}});
  return a;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t k; (k = s.find(',', start)) != std::string::npos; start = k + 1) {
    parts.push_back(s.substr(start, k - start));
  }
  parts.push_back(s.substr(start));
  return parts;
}

void make_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec || !fs::is_directory(p)) {
    throw InputError(fmt::format("{}: cannot create the directory: {}", p.string(), ec.message()));
  }
}

}  // namespace

std::optional<std::vector<std::size_t>> array_indices(const std::string& list, std::size_t tasks) {
  std::vector<std::size_t> v;
  for (const std::string& part : split_list(list)) {
    const size_t dash = part.find('-');
    const std::string lo = part.substr(0, dash);
    const std::string hi = dash == std::string::npos ? lo : part.substr(dash + 1);
    for (const std::string& n : {lo, hi}) {
      if (n.empty() || n.size() > 9 || n.find_first_not_of("0123456789") != std::string::npos) {
        return std::nullopt;
      }
    }
    const size_t a = std::stoul(lo), b = std::stoul(hi);
    if (b < a || b >= tasks) return std::nullopt;
    for (size_t i = a; i <= b; ++i) v.push_back(i);
  }
  return v;
}

Manifest manifest_from_plan(const Plan& plan) {
  Manifest m;
  json grid = json::array();
  for (const GridAxis& a : plan.grid)
    grid.push_back({{"key", a.key}, {"values", settings_json(a.values)}});
  json points = json::array();
  for (const Point& p : plan.points) {
    points.push_back({{"name", p.name},
                      {"label", p.label},
                      {"values", settings_json(p.values)},
                      {"config", p.config_text}});
    m.points.push_back({p.name, p.label});
  }
  m.plan = {{"config", plan.config},           {"seeds", plan.seeds},
            {"set", settings_json(plan.sets)}, {"grid", grid},
            {"run_flags", plan.run_flags},     {"points", points}};
  m.run_flags = plan.run_flags;
  for (const Task& t : plan.tasks) m.tasks.push_back({t.point, t.seed, t.dir, "pending"});
  return m;
}

json manifest_json(const Manifest& m) {
  json tasks = json::array();
  for (size_t i = 0; i < m.tasks.size(); ++i) {
    const TaskEntry& t = m.tasks[i];
    tasks.push_back(
        {{"index", i}, {"point", t.point}, {"seed", t.seed}, {"dir", t.dir}, {"state", t.state}});
  }
  json subs = json::array();
  for (const Submission& s : m.submissions)
    subs.push_back({{"job_id", s.job_id}, {"array", s.array}});
  return {{"format", kManifestFormat},
          {"version", kManifestVersion},
          {"plan", m.plan},
          {"tasks", tasks},
          {"engine", m.engine},
          {"slurm",
           {{"partition", m.slurm.partition},
            {"time", m.slurm.time},
            {"mem", m.slurm.mem},
            {"cpus_per_task", m.slurm.cpus_per_task},
            {"submissions", subs}}}};
}

Manifest load_manifest(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  if (!fs::is_regular_file(file)) {
    throw InputError(fmt::format("{}: not a sweep directory (no sweep.json)", dir.string()));
  }
  const std::string where = file.string();
  const JsonReader r(where);
  const json j = r.parse(read_text_file(file));
  expect_format(j, where, kManifestFormat, kManifestVersion);
  Manifest m;
  m.plan = r.object(j, "", "plan");
  const json& points = r.array(m.plan, "plan", "points");
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string at = JsonReader::index("plan.points", i);
    m.points.push_back({r.string(points[i], at, "name"), r.string(points[i], at, "label")});
  }
  const json& flags = r.array(m.plan, "plan", "run_flags");
  for (size_t i = 0; i < flags.size(); ++i) {
    m.run_flags.push_back(string_in(flags[i], where, JsonReader::index("plan.run_flags", i)));
  }
  const json& tasks = r.array(j, "", "tasks");
  for (size_t i = 0; i < tasks.size(); ++i) {
    const std::string at = JsonReader::index("tasks", i);
    TaskEntry t;
    t.point = static_cast<size_t>(r.integer(tasks[i], at, "point"));
    if (t.point >= m.points.size()) r.fail(at + ".point", "no such point");
    const json& seed = r.member(tasks[i], at, "seed");
    if (!seed.is_number_unsigned()) r.fail(at + ".seed", "expected a seed (whole number)");
    t.seed = seed.get<std::uint64_t>();
    t.dir = r.string(tasks[i], at, "dir");
    if (t.dir.empty() || t.dir.find("..") != std::string::npos || t.dir.front() == '/') {
      r.fail(at + ".dir", "expected a folder inside the sweep directory");
    }
    t.state = r.string(tasks[i], at, "state");
    m.tasks.push_back(std::move(t));
  }
  m.engine = r.string(j, "", "engine");
  const json& slurm = r.object(j, "", "slurm");
  m.slurm.partition = r.string(slurm, "slurm", "partition");
  m.slurm.time = r.string(slurm, "slurm", "time");
  m.slurm.mem = r.string(slurm, "slurm", "mem");
  m.slurm.cpus_per_task = static_cast<int>(r.integer(slurm, "slurm", "cpus_per_task"));
  const json& subs = r.array(slurm, "slurm", "submissions");
  for (size_t i = 0; i < subs.size(); ++i) {
    const std::string at = JsonReader::index("slurm.submissions", i);
    Submission sub{r.string(subs[i], at, "job_id"), r.string(subs[i], at, "array")};
    const bool ids =
        !sub.job_id.empty() && sub.job_id.find_first_not_of("0123456789") == std::string::npos;
    if (!ids) r.fail(at + ".job_id", "expected a Slurm job id");
    if (!array_indices(sub.array, m.tasks.size())) {
      r.fail(at + ".array", "expected array indices of the sweep's tasks like 0-3,7");
    }
    m.submissions.push_back(std::move(sub));
  }
  return m;
}

void save_manifest(const fs::path& dir, const Manifest& m) {
  write_file_atomic(dir / "sweep.json", manifest_json(m).dump(2) + "\n");
}

Manifest prepare_sweep_dir(const fs::path& dir, const Plan& plan) {
  Manifest m = manifest_from_plan(plan);
  std::error_code ec;
  if (fs::exists(dir / "sweep.json", ec)) {
    Manifest old = load_manifest(dir);
    if (old.plan != m.plan) {
      throw InputError(fmt::format(
          "{}: holds another sweep (its sweep.json has another config, seeds, --set, --grid or "
          "run flags); give a new --out",
          dir.string()));
    }
    m = std::move(old);
  } else if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    throw InputError(
        fmt::format("{}: exists and is not a sweep directory (no sweep.json)", dir.string()));
  }
  make_dir(dir);
  lock_sweep(dir, "using");
  for (const Task& t : plan.tasks) {
    const fs::path task_dir = dir / t.dir;
    make_dir(task_dir);
    const std::string& text = plan.points[t.point].config_text;
    const fs::path file = task_dir / kTaskConfig;
    if (!fs::exists(file, ec) || read_text_file(file) != text) write_file_atomic(file, text);
  }
  save_manifest(dir, m);
  return m;
}

}  // namespace cvarl::app::sweep
