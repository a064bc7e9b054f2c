#include "cvarl/experiment/run.h"

#include <sys/utsname.h>

#include <chrono>
#include <cstdio>
#include <sstream>

#include <Eigen/Core>
#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <opencv2/core/version.hpp>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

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
    throw InputError(fmt::format("{}: cannot create the run directory: {}", p.string(), ec.message()));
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
  return {{"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"mujoco", mj_version()},
          {"opencv", CV_VERSION},
          {"tomlplusplus", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
          {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                        NLOHMANN_JSON_VERSION_PATCH)},
          {"fmt", FMT_VERSION}};
}

}  // namespace

int run_experiment(const RunOptions& opt) {
  using clock = std::chrono::steady_clock;
  ExperimentConfig cfg = load_experiment_config(opt.config);
  if (opt.world != "sim" && opt.world != "both") {
    throw InputError("--world: must be sim or both, got " + opt.world);
  }
  if (!opt.baselines) cfg.baselines.methods.clear();
  make_dir(opt.out);
  make_dir(opt.out / "models");
  make_dir(opt.out / "agents");
  make_dir(opt.out / "replays");
  {
    std::ostringstream ss;
    ss << cfg.raw;
    write_file_atomic(opt.out / "config.toml", ss.str() + "\n");
  }

  nlohmann::json times;
  auto t0 = clock::now();
  Progress::clear_history();
  SimulationResult sim = run_simulation(cfg, opt.seed);
  times["simulation_s"] = std::chrono::duration<double>(clock::now() - t0).count();

  std::unique_ptr<RealResult> real;
  if (opt.world == "both") {
    auto t1 = clock::now();
    real = std::make_unique<RealResult>(run_real(cfg, opt.seed, sim));
    times["real_s"] = std::chrono::duration<double>(clock::now() - t1).count();
  }

  nlohmann::json results;
  results["format"] = "cvarl.results";
  results["version"] = 1;
  results["seed"] = opt.seed;
  nlohmann::json table1 = nlohmann::json::array();
  for (const auto& row : sim.identification.rows) table1.push_back(to_json(row, true));
  if (real) {
    for (const auto& row : real->identification.rows) table1.push_back(to_json(row, true));
  }
  results["table1"] = table1;
  results["evaluation"]["sim"] = method_json(sim.cva);
  if (real) {
    results["evaluation"]["real"] = to_json(real->after);
    results["table2"] = {{"before", to_json(real->before)}, {"after", to_json(real->after)}};
    results["swap"] = real->swap;
  }
  nlohmann::json comparison;
  comparison["cva"] = method_json(sim.cva);
  for (const auto& m : sim.comparison) comparison[m.method] = method_json(m);
  results["comparison"] = comparison;

  // Models and agents, each in a file that loads back.
  const auto& spec = cfg.world;
  for (size_t r = 0; r < sim.identification.models.size(); ++r) {
    auto targets = modelled_targets(spec, static_cast<int>(r));
    for (size_t k = 0; k < targets.size(); ++k) {
      std::string name = fmt::format("{}_{}_simulation.json", spec.robots[r].name,
                                     target_name(spec, static_cast<int>(r), targets[k]));
      sysid::save_model(sim.identification.models[r][k], opt.out / "models" / name);
    }
  }
  if (real) {
    for (size_t r = 0; r < real->identification.models.size(); ++r) {
      auto targets = modelled_targets(spec, static_cast<int>(r));
      for (size_t k = 0; k < targets.size(); ++k) {
        std::string name = fmt::format("{}_{}_real.json", spec.robots[r].name,
                                       target_name(spec, static_cast<int>(r), targets[k]));
        sysid::save_model(real->identification.models[r][k], opt.out / "models" / name);
      }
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
      write_file_atomic(opt.out / "agents" / fmt::format("{}_{}.json", m->method, spec.robots[r].name),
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

  results["paper"] = {
      {"table2", {{"before", {{"trials", 100}, {"shoot_success", 57}, {"pass_success", 30},
                              {"collisions", 25}, {"avg_steps", 563}}},
                  {"after", {{"trials", 50}, {"shoot_success", 32}, {"pass_success", 22},
                             {"collisions", 6}, {"avg_steps", 483}}}}}};
  write_file_atomic(opt.out / "results.json", results.dump(2) + "\n");

  // The log of the run's phases, and their wall times.
  std::string log;
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& rec : Progress::history()) {
    log += fmt::format("{}: {} {} in {:.2f} s\n", rec.label, rec.done, rec.unit, rec.seconds);
    phases.push_back({{"phase", rec.label}, {"count", rec.done}, {"unit", rec.unit}, {"seconds", rec.seconds}});
  }
  times["phases"] = phases;
  write_file_atomic(opt.out / "run.log", log);

  struct utsname u{};
  ::uname(&u);
  nlohmann::json prov = {{"git_commit", git_commit()},
                         {"cvarl_version", CVARL_VERSION_STRING},
                         {"libraries", library_versions()},
                         {"seed", opt.seed},
                         {"config", opt.config.string()},
                         {"machine", fmt::format("{} {} {}", u.sysname, u.release, u.machine)},
                         {"wall_times", times}};
  write_file_atomic(opt.out / "provenance.json", prov.dump(2) + "\n");
  std::fprintf(stderr, "cvarl run: wrote %s/results.json\n", opt.out.string().c_str());
  return 0;
}

}  // namespace cvarl::experiment
