// A run's learned robots (cvarl._cvarl.Team): the agents of
// agents/<method>_<robot>.json over the state sources of their method (the
// CVA source on models/<robot>_<target>_simulation.json for "cva"), deciding
// as experiment::run_trials does in the method's evaluation: one engine per
// trial seeded with the trial's seed, the random policy's draws every step,
// a decision when the agent's discrete state changes or max_hold steps have
// passed, the action held in between. The real world's methods are those
// of experiment::run_real: "real" (the after trials: agents/real_<robot>.json,
// greedy) and "real_before" (the simulation's CVA agents exploring
// [learn] explore_real), on the real phase's sources and with its passer,
// which backs off and stops after a pass. Observations come as the flat rows
// of world_env.h and go back into world::Observation.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/experiment/config.h"
#include "cvarl/experiment/rollout.h"
#include "cvarl/experiment/simulation.h"
#include "cvarl/experiment/state_source.h"
#include "cvarl/experiment/transfer.h"
#include "cvarl/experiment/trials.h"
#include "cvarl/sysid/model.h"
#include "world_env.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace cvarl::python {
namespace {

using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Reads robot `robot`'s row (observation_size entries) back into `o`.
void read_observation(const double* row, int robot, int robots, world::Observation& o) {
  world::lay_out_observation(robot, robots, o);
  for (world::Features& f : o.targets) {
    const int k = f.size();
    f.v.fill(0.0);
    for (int j = 0; j < k; ++j) f.v[static_cast<std::size_t>(j)] = row[j];
    f.visible = row[k] > 0.5;
    row += k + 1;
  }
}

class Team {
 public:
  Team(const std::string& dir, const std::string& method) : method_(method) {
    const fs::path root(dir);
    cfg_ = experiment::load_experiment_config(root / "config.toml");
    const world::WorldSpec& spec = cfg_.world;
    const int robots = static_cast<int>(spec.robots.size());
    const bool real = method == "real" || method == "real_before";
    opt_ = experiment::base_trial_options(cfg_, 0, real);
    if (method == "real") {
      opt_.trials = cfg_.evaluation.real_after_trials;
      opt_.phase = experiment::kPhaseRealAfter;
    } else if (method == "real_before") {
      opt_.trials = cfg_.evaluation.real_before_trials;
      opt_.phase = experiment::kPhaseRealBefore;
      opt_.explore_rate = cfg_.learn.explore_real;
    } else {
      opt_.trials = cfg_.evaluation.sim_trials;
      opt_.phase = experiment::kPhaseEvaluate;
    }
    if (method == "real") {
      const fs::path first = root / "agents" / ("real_" + spec.robots.front().name + ".json");
      if (!fs::exists(first)) {
        throw InputError("method \"real\": " + first.string() +
                         " is missing: the run has no real world (cvarl run --world both)");
      }
    }
    for (int r = 0; r < robots; ++r) {
      const std::string& name = spec.robots[static_cast<std::size_t>(r)].name;
      std::unique_ptr<experiment::StateSource> src;
      if (method == "cva" || method == "real_before" ||
          (method == "real" && cfg_.learn.transfer == "keep")) {
        src = experiment::make_cva_source(spec, r, load_models(root, r, "simulation"),
                                          cfg_.learn.axes_per_target);
        if (real) src = experiment::real_world_source(cfg_, std::move(src));
      } else if (method == "real") {
        src = experiment::make_cva_source(spec, r, load_models(root, r, "real"),
                                          cfg_.learn.axes_per_target);
      } else if (method == "raw" || method == "random") {
        src = experiment::make_raw_source(spec, r);
      } else if (method == "window") {
        src = experiment::make_window_source(spec, r, cfg_.baselines.window);
      } else if (method == "true_state") {
        src = experiment::make_true_source(spec, r);
      } else {
        throw InputError("method: \"" + method +
                         "\" is not a method (known: cva, raw, window, true_state, random; "
                         "real, real_before)");
      }
      std::unique_ptr<experiment::Agent> agent;
      if (method != "random") {
        const std::string prefix = method == "real_before" ? "cva" : method;
        const fs::path file = root / "agents" / (prefix + "_" + name + ".json");
        agent = experiment::load_agent(parse_json(slurp(file), file.string()),
                                       spec.robots[static_cast<std::size_t>(r)].role);
      }
      sources_.push_back(std::move(src));
      agents_.push_back(std::move(agent));
      passer_.push_back(spec.robots[static_cast<std::size_t>(r)].role == world::Role::Passer);
    }
    held_.resize(static_cast<std::size_t>(robots));
    obs_.resize(static_cast<std::size_t>(robots));
    random_actions_.resize(static_cast<std::size_t>(robots));
    random_ = std::make_unique<experiment::RandomHoldPolicy>(robots, opt_.hold_min, opt_.hold_max);
    state_.robots.resize(static_cast<std::size_t>(robots));
  }

  int robots() const { return static_cast<int>(sources_.size()); }

  // Trial start: the trial's engine, empty histories, no decision held.
  void reset(std::uint64_t seed) {
    rng_.seed(seed);
    random_->reset();
    for (auto& s : sources_) s->reset();
    for (auto& h : held_) h.active = false;
    passed_ = false;
    steps_after_pass_ = 0;
  }

  // Every robot's action for one step (run_trials' order: the random
  // policy's draws, then each robot in turn). `pass`: the step that gave
  // the observations had a pass (false at a trial's start).
  py::array_t<long> act_all(const Rows& rows, const py::object& state, bool pass) {
    check_rows(rows, robots(), "observations");
    set_state(state);
    if (passed_) ++steps_after_pass_;
    passed_ = passed_ || pass;
    random_->act(rng_, random_actions_);
    py::array_t<long> out(robots());
    for (int i = 0; i < robots(); ++i) {
      out.mutable_data()[i] = decide(i, rows.data() + i * observation_size(robots()));
    }
    return out;
  }

  // Robot i's action alone (no draws of the random policy).
  int act_one(int i, const Rows& row, const py::object& state) {
    if (i < 0 || i >= robots()) throw InputError("robot index out of range");
    check_rows(row, 1, "observation");
    set_state(state);
    return decide(i, row.data());
  }

  // The state source alone: robot i observes `row` (its state vector is
  // returned), then commit() passes the action it took.
  Eigen::VectorXd observe(int i, const Rows& row, const py::object& state) {
    if (i < 0 || i >= robots()) throw InputError("robot index out of range");
    check_rows(row, 1, "observation");
    set_state(state);
    const std::size_t k = static_cast<std::size_t>(i);
    read_observation(row.data(), i, robots(), obs_[k]);
    sources_[k]->observe(obs_[k], state_);
    return sources_[k]->state();
  }
  void commit(int i, long action) {
    if (i < 0 || i >= robots()) throw InputError("robot index out of range");
    sources_[static_cast<std::size_t>(i)]->commit(action_of(action, i));
  }
  int state_size(int i) const {
    return static_cast<int>(sources_.at(static_cast<std::size_t>(i))->state().size());
  }

  // The agent's state vector of its last observation.
  Eigen::VectorXd state_vector(int i) const {
    return sources_.at(static_cast<std::size_t>(i))->state();
  }
  std::string describe(int i) const {
    const auto& a = agents_.at(static_cast<std::size_t>(i));
    return a ? a->describe() : "random";
  }
  const experiment::ExperimentConfig& config() const { return cfg_; }
  const experiment::TrialOptions& options() const { return opt_; }
  std::string world() const {
    return method_ == "real" || method_ == "real_before" ? "real" : "sim";
  }

 private:
  struct Held {
    bool active = false;
    int action = 0;
    std::uint64_t key = 0;
    int steps = 0;
  };

  void check_rows(const Rows& rows, int count, const char* what) const {
    const py::ssize_t size = observation_size(robots());
    const bool ok = (count == 1 && rows.ndim() == 1 && rows.shape(0) == size) ||
                    (rows.ndim() == 2 && rows.shape(0) == count && rows.shape(1) == size);
    if (!ok) {
      throw InputError(std::string(what) + ": expected " +
                       (count == 1 ? "shape (" : "shape (" + std::to_string(count) + ", ") +
                       std::to_string(size) + "), one row per robot of the world's layout");
    }
  }

  // The true world state, read by the true_state source only (None: zeros).
  void set_state(const py::object& state) {
    if (state.is_none()) return;
    const py::dict d = state.cast<py::dict>();
    const auto robots_list = d["robots"].cast<std::vector<std::vector<double>>>();
    const auto ball = d["ball"].cast<std::vector<double>>();
    if (static_cast<int>(robots_list.size()) != robots() || ball.size() != 4) {
      throw InputError("state: expected SoccerEnv.state()'s robots and ball");
    }
    for (std::size_t r = 0; r < robots_list.size(); ++r) {
      const auto& p = robots_list[r];
      if (p.size() != 5) throw InputError("state: a robot is (x, y, theta, speed, steer)");
      state_.robots[r].pose = {p[0], p[1], p[2]};
      state_.robots[r].speed = p[3];
      state_.robots[r].steer = p[4];
    }
    state_.ball = {ball[0], ball[1], ball[2], ball[3]};
    state_.step = d["step"].cast<std::int64_t>();
  }

  // Robot r's models of its modelled targets, identified in `phase`
  // ("simulation" or "real"): models/<robot>_<target>_<phase>.json.
  std::vector<sysid::Model> load_models(const fs::path& root, int r,
                                        const std::string& phase) const {
    const world::WorldSpec& spec = cfg_.world;
    std::vector<sysid::Model> models;
    for (int t : experiment::modelled_targets(spec, r)) {
      models.push_back(
          sysid::load_model(root / "models" /
                            (spec.robots[static_cast<std::size_t>(r)].name + "_" +
                             experiment::target_name(spec, r, t) + "_" + phase + ".json")));
    }
    return models;
  }

  int decide(int i, const double* row) {
    const std::size_t k = static_cast<std::size_t>(i);
    read_observation(row, i, robots(), obs_[k]);
    experiment::StateSource& src = *sources_[k];
    src.observe(obs_[k], state_);
    int chosen = 0;
    if (passed_ && opt_.passer_stops_after_pass && passer_[k]) {
      // The passer's task ended with its pass: it backs out of the
      // shooter's way (kActions[4]) for passer_back_steps, then stops.
      chosen = steps_after_pass_ < opt_.passer_back_steps ? 4 : 0;
    } else if (!agents_[k]) {
      chosen = experiment::action_index(random_actions_[k]);
    } else {
      Held& h = held_[k];
      const std::uint64_t key = agents_[k]->key(src.state());
      if (!h.active || key != h.key || h.steps >= opt_.max_hold) {
        h.action = agents_[k]->act(src.state(), rng_, opt_.explore_rate);
        h.key = key;
        h.steps = 0;
        h.active = true;
      }
      chosen = h.action;
      h.steps += 1;
    }
    src.commit(world::kActions[static_cast<std::size_t>(chosen)]);
    return chosen;
  }

  std::string method_;
  experiment::ExperimentConfig cfg_;
  experiment::TrialOptions opt_;
  std::vector<std::unique_ptr<experiment::StateSource>> sources_;
  std::vector<std::unique_ptr<experiment::Agent>> agents_;
  std::vector<Held> held_;
  std::vector<char> passer_;
  bool passed_ = false;       // the ball has been passed in this trial
  int steps_after_pass_ = 0;  // steps since the step with the pass
  std::vector<world::Observation> obs_;
  std::vector<world::Action> random_actions_;
  std::unique_ptr<experiment::RandomHoldPolicy> random_;
  std::mt19937_64 rng_;
  world::WorldState state_;
};

}  // namespace

void bind_agents(py::module_& m) {
  m.def("trial_seed", &experiment::trial_seed, py::arg("run_seed"), py::arg("phase"),
        py::arg("index"));
  m.attr("EVALUATION_PHASE") = experiment::kPhaseEvaluate;
  py::class_<Team>(m, "Team", "A run's robots of one method, acting as in its evaluation.")
      .def(py::init<const std::string&, const std::string&>(), py::arg("dir"), py::arg("method"))
      .def("reset", &Team::reset, py::arg("seed"))
      .def("act_all", &Team::act_all, py::arg("rows"), py::arg("state"), py::arg("passed") = false)
      .def("act_one", &Team::act_one, py::arg("robot"), py::arg("row"), py::arg("state"))
      .def("state_vector", &Team::state_vector, py::arg("robot"))
      .def("observe", &Team::observe, py::arg("robot"), py::arg("row"), py::arg("state"))
      .def("commit", &Team::commit, py::arg("robot"), py::arg("action"))
      .def("state_size", &Team::state_size, py::arg("robot"))
      .def("describe", &Team::describe, py::arg("robot"))
      .def_property_readonly("num_robots", &Team::robots)
      .def_property_readonly("world", &Team::world)
      .def_property_readonly("trials", [](const Team& t) { return t.options().trials; })
      .def_property_readonly("phase", [](const Team& t) { return t.options().phase; })
      .def_property_readonly("passer_back_steps", [](const Team& t) {
        return t.options().passer_stops_after_pass ? t.options().passer_back_steps : 0;
      });
}

}  // namespace cvarl::python
