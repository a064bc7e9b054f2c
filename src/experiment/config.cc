#include "cvarl/experiment/config.h"

#include <fmt/format.h>

#include "cvarl/core/error.h"
#include "cvarl/core/toml_reader.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::experiment {

namespace {

const toml::table* section(const toml::table& root, const char* name, const std::string& source) {
  const toml::node* n = root.get(name);
  if (n == nullptr) return nullptr;
  if (!n->is_table()) {
    throw InputError(
        fmt::format("{}:{}: {}: expected a table", source, n->source().begin.line, name));
  }
  return n->as_table();
}

SysidConfig read_sysid(const toml::table* t, const std::string& src) {
  SysidConfig c;
  TomlReader r(t, src, "sysid");
  c.estimate_trials = r.integer("estimate_trials", c.estimate_trials, 1, 100000);
  c.max_lag = r.integer("max_lag", c.max_lag, 1, 30);
  c.max_order = r.integer("max_order", c.max_order, 1, 60);
  r.finish();
  return c;
}

LearnConfig read_learn(const toml::table* t, const std::string& src) {
  LearnConfig c;
  TomlReader r(t, src, "learn");
  c.gamma = r.number("gamma", c.gamma, 0.0, 0.999999);
  c.explore_real = r.number("explore_real", c.explore_real, 0.0, 1.0);
  c.bins = r.integer("bins", c.bins, 1, 64);
  c.min_autocorrelation = r.number("min_autocorrelation", c.min_autocorrelation, -1.0, 1.0);
  c.goal_axes = r.integer("goal_axes", c.goal_axes, -1, 60);
  c.real_lookahead = r.boolean("real_lookahead", c.real_lookahead);
  c.max_hold = r.integer("max_hold", c.max_hold, 1, 10000);
  c.margin = r.number("margin", c.margin, 0.0, 1e6);
  c.margin_relative = r.boolean("margin_relative", c.margin_relative);
  c.lambda = r.number("lambda", c.lambda, 0.0, 1.0);
  c.relearn_lambda = r.number("relearn_lambda", c.relearn_lambda, 0.0, 1.0);
  c.transfer = r.string("transfer", c.transfer, {"keep", "mode"});
  r.finish();
  return c;
}

ScheduleConfig read_schedule(const toml::table* t, const std::string& src) {
  ScheduleConfig c;
  TomlReader r(t, src, "schedule");
  c.passer_trials = r.integer("passer_trials", c.passer_trials, 1, 10000000);
  c.shooter_trials = r.integer("shooter_trials", c.shooter_trials, 1, 10000000);
  c.curve_window = r.integer("curve_window", c.curve_window, 1, 100000);
  c.relearn_trials = r.integer("relearn_trials", c.relearn_trials, 0, 10000000);
  c.real_passer_after_pass =
      r.string("real_passer_after_pass", c.real_passer_after_pass, {"play", "back"});
  c.passer_again_trials = r.integer("passer_again_trials", c.passer_again_trials, 0, 10000000);
  c.restarts = r.integer("restarts", c.restarts, 1, 100);
  c.restart_trials = r.integer("restart_trials", c.restart_trials, 1, 1000000);
  r.finish();
  return c;
}

EvaluationConfig read_evaluation(const toml::table* t, const std::string& src) {
  EvaluationConfig c;
  TomlReader r(t, src, "evaluation");
  c.sim_trials = r.integer("sim_trials", c.sim_trials, 1, 1000000);
  c.real_before_trials = r.integer("real_before_trials", c.real_before_trials, 1, 1000000);
  c.real_after_trials = r.integer("real_after_trials", c.real_after_trials, 1, 1000000);
  r.finish();
  return c;
}

BaselinesConfig read_baselines(const toml::table* t, const std::string& src) {
  BaselinesConfig c;
  TomlReader r(t, src, "baselines");
  c.methods = r.strings("methods", c.methods, {"raw", "window", "true_state", "random"});
  c.window = r.integer("window", c.window, 1, 16);
  r.finish();
  return c;
}

}  // namespace

ExperimentConfig experiment_config_from_toml(const toml::table& root, const std::string& source) {
  static const char* kTables[] = {"world",    "real",       "sysid",    "learn",
                                  "schedule", "evaluation", "baselines"};
  for (const auto& [k, v] : root) {
    bool known = false;
    for (const char* t : kTables) known = known || k.str() == t;
    if (!known) {
      throw InputError(
          fmt::format("{}:{}: unknown key {}", source, k.source().begin.line, k.str()));
    }
  }
  ExperimentConfig c;
  c.source = source;
  c.world = world::world_spec_from_toml(root, source);
  // The protocol learns one shooter and at most one passer, in turn;
  // goalkeepers play the scripted keeper (trials.h, Behaviour::Scripted).
  for (world::Role role : {world::Role::Passer, world::Role::Shooter}) {
    int count = 0;
    for (const auto& r : c.world.robots) count += r.role == role ? 1 : 0;
    if (role == world::Role::Shooter && count == 0) {
      throw InputError(fmt::format(
          "{}: world.robots: the experiment needs a robot with role \"shooter\"", source));
    }
    if (count > 1) {
      throw InputError(fmt::format(
          "{}: world.robots: the experiment learns one {} and has {} (other robots may be "
          "goalkeepers)",
          source, world::role_name(role), count));
    }
  }
  c.real = world::real_spec_from_toml(root, source);
  world::check_real_spec(c.real, c.world, source);
  c.sysid = read_sysid(section(root, "sysid", source), source);
  c.learn = read_learn(section(root, "learn", source), source);
  c.schedule = read_schedule(section(root, "schedule", source), source);
  c.evaluation = read_evaluation(section(root, "evaluation", source), source);
  c.baselines = read_baselines(section(root, "baselines", source), source);
  c.raw = root;
  return c;
}

ExperimentConfig load_experiment_config(const std::filesystem::path& path) {
  // The world's reader: a parse error is file:line and toml++'s description
  // made printable (it may quote a newline or other bytes of the file; found
  // by fuzz_config), and an empty file is refused, not taken for the defaults.
  return experiment_config_from_toml(world::parse_config_file(path), path.string());
}

}  // namespace cvarl::experiment
