#include "cvarl/experiment/run.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <sys/utsname.h>
#include <toml++/toml.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>
#include <sstream>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"
#include "cvarl/experiment/frames.h"
#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/replay.h"
#include "cvarl/experiment/transfer.h"
#include "cvarl/sysid/model.h"

namespace cvarl::experiment {

namespace fs = std::filesystem;

namespace {

void make_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec || !fs::is_directory(p)) {
    throw InputError(
        fmt::format("{}: cannot create the run directory: {}", p.string(), ec.message()));
  }
}

std::string git_commit() {
  std::string out;
  FILE* f = ::popen("git -C " CVARL_SOURCE_DIR " rev-parse HEAD 2>/dev/null", "r");
  if (f == nullptr) return "unknown";
  char buf[128];
  while (std::fgets(buf, sizeof buf, f) != nullptr) out += buf;
  ::pclose(f);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

nlohmann::json method_json(const MethodResult& m) { return to_json(m.evaluation); }

nlohmann::json library_versions() {
  return {{"eigen",
           fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"mujoco", mj_version()},
          {"opencv", CV_VERSION},
          {"tomlplusplus", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
          {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                        NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
          {"fmt", FMT_VERSION}};
}

std::string config_text(const ExperimentConfig& cfg) {
  std::ostringstream ss;
  ss << cfg.raw;
  return ss.str() + "\n";
}

// Temporaries a killed process left beside the files it was writing
// (core/atomic_file.h names them <file>.tmp.<pid>).
void remove_temporaries(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> found;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const size_t k = name.rfind(".tmp.");
    if (k == std::string::npos || k + 5 == name.size()) continue;
    if (name.find_first_not_of("0123456789", k + 5) != std::string::npos) continue;
    if (it->is_regular_file(ec)) found.push_back(it->path());
  }
  for (const auto& p : found) fs::remove(p, ec);
}

// What `cvarl run` needs to know about the run it is doing.
struct RunPlan {
  ExperimentConfig cfg;
  std::uint64_t seed = 1;
  std::string world;
  bool baselines = true;
  std::string config_path;  // as given when the run started
};

[[noreturn]] void refuse(const fs::path& dir, const std::string& what) {
  throw InputError(fmt::format("{}: cannot resume: {}", dir.string(), what));
}

// The plan of a resumed run: its checkpoint's, after checking that the run
// directory's config and every option given agree with it.
RunPlan resume_plan(const RunOptions& opt, const Checkpoint& ck) {
  const nlohmann::json& id = ck.identity();
  const fs::path state = opt.out / "checkpoint" / "state.json";
  auto field = [&](const char* key) -> const nlohmann::json& {
    auto it = id.find(key);
    if (it == id.end()) {
      throw InputError(fmt::format("{}: key 'identity.{}': missing", state.string(), key));
    }
    return *it;
  };
  RunPlan plan;
  const nlohmann::json& text = field("config");
  const nlohmann::json& seed = field("seed");
  const nlohmann::json& world = field("world");
  const nlohmann::json& baselines = field("baselines");
  const nlohmann::json& path = field("config_path");
  if (!text.is_string() || !seed.is_number_unsigned() || !world.is_string() ||
      !baselines.is_boolean() || !path.is_string()) {
    throw InputError(state.string() + ": key 'identity': damaged (config, seed, world, baselines)");
  }
  const fs::path config_file = opt.out / "config.toml";
  if (read_text_file(config_file) != text.get<std::string>()) {
    throw InputError(config_file.string() +
                     ": cannot resume: differs from the config the run started with "
                     "(checkpoint/state.json)");
  }
  plan.cfg = load_experiment_config(config_file);
  plan.seed = seed.get<std::uint64_t>();
  plan.world = world.get<std::string>();
  plan.baselines = baselines.get<bool>();
  plan.config_path = path.get<std::string>();
  if (opt.config_given &&
      config_text(load_experiment_config(opt.config)) != text.get<std::string>()) {
    throw InputError(opt.config.string() + ": cannot resume " + opt.out.string() +
                     ": differs from the run's config.toml");
  }
  if (opt.seed_given && opt.seed != plan.seed) {
    refuse(opt.out, fmt::format("--seed {} differs from the run's seed {}", opt.seed, plan.seed));
  }
  if (opt.world_given && opt.world != plan.world) {
    refuse(opt.out,
           fmt::format("--world {} differs from the run's --world {}", opt.world, plan.world));
  }
  if (opt.baselines_given && opt.baselines != plan.baselines) {
    refuse(opt.out, plan.baselines ? "--no-baselines differs from the run (with baselines)"
                                   : "the run was started with --no-baselines");
  }
  if (!plan.baselines) plan.cfg.baselines.methods.clear();
  const nlohmann::json version = id.value("cvarl_version", nlohmann::json());
  const nlohmann::json commit = id.value("git_commit", nlohmann::json());
  if (version != CVARL_VERSION_STRING || commit != git_commit()) {
    std::fprintf(stderr,
                 "cvarl run: warning: resuming a run started by another cvarl build (%s, %s); "
                 "results may differ from an uninterrupted run\n",
                 version.dump().c_str(), commit.dump().c_str());
  }
  return plan;
}

}  // namespace

bool run_is_complete(const fs::path& dir) { return Checkpoint::complete_at(dir / "checkpoint"); }

int run_experiment(const RunOptions& opt) {
  using clock = std::chrono::steady_clock;
  const fs::path ckdir = opt.out / "checkpoint";
  RunPlan plan;
  std::unique_ptr<Checkpoint> ck;
  if (opt.resume) {
    if (!opt.checkpoints) throw InputError("--resume: cannot resume with --no-checkpoint");
    if (!Checkpoint::exists(ckdir)) {
      refuse(opt.out,
             fmt::format("no checkpoint ({} is missing)", (ckdir / "state.json").string()));
    }
    ck = Checkpoint::open(ckdir, opt.checkpoint);
    if (ck->is_complete()) {
      std::fprintf(stderr, "cvarl run: %s is already finished (results.json); nothing to resume\n",
                   opt.out.string().c_str());
      return 0;
    }
    plan = resume_plan(opt, *ck);
    remove_temporaries(opt.out);
  } else {
    plan.cfg = load_experiment_config(opt.config);
    plan.seed = opt.seed;
    plan.world = opt.world;
    plan.baselines = opt.baselines;
    plan.config_path = opt.config.string();
    if (opt.world != "sim" && opt.world != "both") {
      throw InputError("--world: must be sim or both, got " + opt.world);
    }
    if (!opt.baselines) plan.cfg.baselines.methods.clear();
  }
  const ExperimentConfig& cfg = plan.cfg;
  make_dir(opt.out);
  make_dir(opt.out / "models");
  make_dir(opt.out / "agents");
  make_dir(opt.out / "replays");
  Progress::clear_history();
  if (!opt.resume) {
    const std::string text = config_text(cfg);
    write_file_atomic(opt.out / "config.toml", text);
    if (opt.checkpoints) {
      nlohmann::json identity = {{"seed", plan.seed},
                                 {"world", plan.world},
                                 {"baselines", plan.baselines},
                                 {"config", text},
                                 {"config_path", plan.config_path},
                                 {"cvarl_version", CVARL_VERSION_STRING},
                                 {"git_commit", git_commit()}};
      ck = Checkpoint::create(ckdir, std::move(identity), opt.checkpoint);
    } else {
      std::error_code ec;
      fs::remove_all(ckdir, ec);  // an old run's checkpoint would not match these results
    }
  }

  StepStore& store = ck ? static_cast<StepStore&>(*ck) : no_checkpoint();
  nlohmann::json times;
  auto t0 = clock::now();
  SimulationResult sim = run_simulation(cfg, plan.seed, store, opt.threads);
  times["simulation_s"] = std::chrono::duration<double>(clock::now() - t0).count();

  std::unique_ptr<RealResult> real;
  if (plan.world == "both") {
    auto t1 = clock::now();
    real = std::make_unique<RealResult>(run_real(cfg, plan.seed, sim, store));
    times["real_s"] = std::chrono::duration<double>(clock::now() - t1).count();
  }

  nlohmann::json results;
  results["format"] = "cvarl.results";
  results["schema_version"] = kResultsSchemaVersion;
  results["seed"] = plan.seed;
  nlohmann::json table1 = nlohmann::json::array();
  for (const auto& row : sim.identification.rows) table1.push_back(to_json(row, true));
  if (real) {
    for (const auto& row : real->identification.rows) table1.push_back(to_json(row, true));
  }
  results["table1"] = table1;
  results["evaluation"]["sim"] = method_json(sim.cva);
  if (real) {
    results["evaluation"]["real"] = to_json(real->after);
    results["table2"] = {{"before", to_json(real->before)},
                         {"after", to_json(real->after)},
                         {"transfer", cfg.learn.transfer}};
    results["swap"] = real->swap;
    results["transfer"] = real->transfer_check;
  }
  nlohmann::json comparison;
  comparison["cva"] = method_json(sim.cva);
  for (const auto& m : sim.comparison) comparison[m.method] = method_json(m);
  results["comparison"] = comparison;
  // [schedule] restarts > 1: every learner's validation, per method.
  nlohmann::json restarts;
  auto add_restarts = [&](const MethodResult& m) {
    for (const auto& r : m.restarts) {
      nlohmann::json e = to_json(r.validation);
      e["robot"] = r.robot;
      e["learner"] = r.learner;
      e["score"] = r.score;
      restarts[m.method].push_back(e);
    }
  };
  add_restarts(sim.cva);
  for (const auto& m : sim.comparison) add_restarts(m);
  if (!restarts.is_null()) results["restarts"] = restarts;

  // Models and agents, each in a file that loads back.
  const auto& spec = cfg.world;
  for (size_t r = 0; r < sim.identification.models.size(); ++r) {
    auto targets = modelled_targets(spec, static_cast<int>(r));
    for (size_t k = 0; k < sim.identification.models[r].size(); ++k) {  // none: scripted
      std::string name = fmt::format("{}_{}_simulation.json", spec.robots[r].name,
                                     target_name(spec, static_cast<int>(r), targets[k]));
      sysid::save_model(sim.identification.models[r][k], opt.out / "models" / name);
    }
  }
  if (real) {
    for (size_t r = 0; r < real->identification.models.size(); ++r) {
      auto targets = modelled_targets(spec, static_cast<int>(r));
      for (size_t k = 0; k < real->identification.models[r].size(); ++k) {
        std::string name = fmt::format("{}_{}_real.json", spec.robots[r].name,
                                       target_name(spec, static_cast<int>(r), targets[k]));
        sysid::save_model(real->identification.models[r][k], opt.out / "models" / name);
      }
      if (real->agents[r].is_null()) continue;  // a scripted robot
      write_file_atomic(opt.out / "agents" / fmt::format("real_{}.json", spec.robots[r].name),
                        real->agents[r].dump() + "\n");
    }
    for (size_t k = 0; k < real->samples.size(); ++k) {
      write_replay(opt.out / "replays" / fmt::format("real_after_{}.json", k), spec, "real",
                   real->samples[k]);
      if (k == 0) write_frames(opt.out / "frames" / "real_after_0", cfg, real->samples[k], 6);
    }
  }
  for (size_t k = 0; k < sim.cva.samples.size(); ++k) {
    write_replay(opt.out / "replays" / fmt::format("sim_eval_{}.json", k), spec, "sim",
                 sim.cva.samples[k]);
  }
  std::vector<const MethodResult*> methods = {&sim.cva};
  for (const auto& m : sim.comparison) methods.push_back(&m);
  for (const MethodResult* m : methods) {
    for (size_t r = 0; r < m->agents.size(); ++r) {
      if (m->agents[r].is_null()) continue;
      write_file_atomic(
          opt.out / "agents" / fmt::format("{}_{}.json", m->method, spec.robots[r].name),
          m->agents[r].dump() + "\n");
    }
  }
  std::vector<Curve> curves = sim.cva.curves;
  for (auto& m : sim.comparison) {
    for (auto c : m.curves) {
      c.phase = m.method + ":" + c.phase;
      curves.push_back(c);
    }
  }
  for (auto& c : curves) {
    if (c.phase.find(':') == std::string::npos) c.phase = "cva:" + c.phase;
  }
  if (real) curves.insert(curves.end(), real->curves.begin(), real->curves.end());
  write_file_atomic(opt.out / "curves.csv", curves_csv(curves));

  results["paper"] = {{"table2",
                       {{"before",
                         {{"trials", 100},
                          {"shoot_success", 57},
                          {"pass_success", 30},
                          {"collisions", 25},
                          {"avg_steps", 563}}},
                        {"after",
                         {{"trials", 50},
                          {"shoot_success", 32},
                          {"pass_success", 22},
                          {"collisions", 6},
                          {"avg_steps", 483}}}}}};
  write_file_atomic(opt.out / "results.json", results.dump(2) + "\n");

  // The log of the run's phases, and their wall times (a resumed run's
  // begins with those of the processes before it).
  std::string log;
  nlohmann::json phases = nlohmann::json::array();
  auto add = [&](const Progress::Record& rec) {
    log += fmt::format("{}: {} {} in {:.2f} s\n", rec.label, rec.done, rec.unit, rec.seconds);
    phases.push_back(
        {{"phase", rec.label}, {"count", rec.done}, {"unit", rec.unit}, {"seconds", rec.seconds}});
  };
  if (opt.resume) {
    for (const auto& rec : ck->earlier_history()) add(rec);
    const std::string partial = ck->resumed_partial();
    log += fmt::format("resumed from the checkpoint: {} steps finished{}\n", ck->resumed_steps(),
                       partial.empty() ? "" : ", " + partial + " in progress");
  }
  for (const auto& rec : Progress::history()) add(rec);
  times["phases"] = phases;
  if (opt.resume) times["resumed"] = true;
  write_file_atomic(opt.out / "run.log", log);

  struct utsname u {};
  ::uname(&u);
  nlohmann::json prov = {{"git_commit", git_commit()},
                         {"cvarl_version", CVARL_VERSION_STRING},
                         {"libraries", library_versions()},
                         {"seed", plan.seed},
                         {"config", plan.config_path},
                         {"machine", fmt::format("{} {} {}", u.sysname, u.release, u.machine)},
                         {"wall_times", times}};
  write_file_atomic(opt.out / "provenance.json", prov.dump(2) + "\n");
  if (ck && !opt.defer_complete) ck->complete();
  std::fprintf(stderr, "cvarl run: wrote %s/results.json\n", opt.out.string().c_str());
  return 0;
}

}  // namespace cvarl::experiment
