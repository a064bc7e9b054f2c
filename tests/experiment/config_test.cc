// The experiment config (experiment/config.h): every key is checked, and a
// bad one is an InputError naming the file, the line and the dotted key.
#include "cvarl/experiment/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/experiment/protocol.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

using testing::set_table;
using testing::TempDir;
using testing::tiny_table;
using testing::to_text;

// The 1-based line of `key = ...` inside the table header `[table]` of `text`,
// or 0 when it is not there.
int line_of(const std::string& text, const std::string& table, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool inside = table.empty();
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line[0] == '[') {
      inside = line == "[" + table + "]";
      continue;
    }
    if (inside && line.rfind(key + " ", 0) == 0) return n;
  }
  return 0;
}

// Writes `root` to a file and loads it; returns the InputError's message
// (an empty string and a test failure when it loads).
std::string load_error(const TempDir& dir, const toml::table& root,
                       std::string* path_out = nullptr) {
  const auto path = dir.write("config.toml", root);
  if (path_out != nullptr) *path_out = path.string();
  try {
    load_experiment_config(path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "the config loaded:\n" << to_text(root);
  return {};
}

// `[table] key = value` replaces the table of the tiny config; the error must
// name the file, the key's line and the dotted key.
template <typename V>
void expect_key_error(const std::string& table, const std::string& key, V value,
                      const std::string& what = "") {
  TempDir dir;
  toml::table root = tiny_table();
  toml::table t;
  if (const toml::table* old = root.get_as<toml::table>(table)) t = *old;
  t.insert_or_assign(key, value);
  set_table(root, table, t);
  std::string path;
  const std::string msg = load_error(dir, root, &path);
  const int line = line_of(to_text(root), table, key);
  ASSERT_GT(line, 0) << to_text(root);
  EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ":"), std::string::npos)
      << "file and line " << path << ":" << line << " not in: " << msg;
  EXPECT_NE(msg.find(table + "." + key), std::string::npos) << msg;
  if (!what.empty()) {
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "more than one line: " << msg;
}

TEST(ExperimentConfig, UnknownTopLevelKeyNamesFileAndKey) {
  TempDir dir;
  toml::table root = tiny_table();
  root.insert_or_assign("learning", toml::table{{"gamma", 0.9}});
  std::string path;
  const std::string msg = load_error(dir, root, &path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("learning"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown"), std::string::npos) << msg;
}

TEST(ExperimentConfig, UnknownKeyInLearnNamesDottedKeyAndLine) {
  expect_key_error("learn", "gama", 0.9, "unknown");
}

TEST(ExperimentConfig, UnknownKeyInEachProtocolTableIsAnError) {
  expect_key_error("sysid", "estimate_trial", 3, "unknown");
  expect_key_error("schedule", "shooter", 3, "unknown");
  expect_key_error("evaluation", "trials", 3, "unknown");
  expect_key_error("baselines", "method", "raw", "unknown");
}

TEST(ExperimentConfig, WrongTypeNamesDottedKey) {
  expect_key_error("learn", "gamma", "high", "number");
  expect_key_error("schedule", "passer_trials", 2.5, "integer");
  expect_key_error("sysid", "max_lag", true, "integer");
  expect_key_error("baselines", "methods", "raw", "array");
  expect_key_error("learn", "margin_relative", "yes");
  expect_key_error("learn", "lambda", "high", "number");
}

TEST(ExperimentConfig, OutOfRangeValueNamesDottedKey) {
  expect_key_error("learn", "gamma", 1.5);
  expect_key_error("evaluation", "sim_trials", 0);
  expect_key_error("sysid", "max_order", 1000);
  expect_key_error("baselines", "methods", toml::array{"raw", "q_magic"}, "q_magic");
  expect_key_error("learn", "lambda", 1.5);
  expect_key_error("learn", "transfer", "mean");  // keep or mode
  expect_key_error("learn", "margin", -0.1);
  expect_key_error("learn", "relearn_lambda", 1.5);
  expect_key_error("learn", "real_lookahead", 1);
  expect_key_error("schedule", "restarts", 0);
  expect_key_error("schedule", "restart_trials", 0);
  expect_key_error("schedule", "passer_again_trials", -1);
  expect_key_error("schedule", "real_passer_after_pass", "stop");  // play or back
}

// Options measured and not adopted are not options (docs/experiments.md):
// a config that still sets one is refused by name.
TEST(ExperimentConfig, OptionsThatAreNotTheMethodAreUnknownKeys) {
  expect_key_error("learn", "traces", "naive", "unknown");
  expect_key_error("learn", "margin_spread", "median", "unknown");
  expect_key_error("learn", "stuck_action", "random", "unknown");
  expect_key_error("learn", "goal_share", 0.5, "unknown");
  expect_key_error("schedule", "real_choice", 4, "unknown");
  expect_key_error("schedule", "shooter_choice", "first", "unknown");
  expect_key_error("evaluation", "real_after_explore", 0.1, "unknown");
  // Fixed parts of the method (config.h's static constexpr members).
  expect_key_error("sysid", "hold_max", 4, "unknown");
  expect_key_error("sysid", "method", "arx", "unknown");
  expect_key_error("learn", "alpha_min", 0.1, "unknown");
  expect_key_error("learn", "epsilon_start", 0.5, "unknown");
  expect_key_error("learn", "axes_per_target", 2, "unknown");
  expect_key_error("schedule", "restart_collision_weight", 1.0, "unknown");
  expect_key_error("schedule", "passer_back_steps", 10, "unknown");
}

// The defaults are the method: configs/paper.toml's protocol tables say
// exactly what the structs' defaults say, so a config without them runs the
// paper's experiment as paper.toml does.
TEST(ExperimentConfig, PaperTomlsProtocolTablesAreTheDefaults) {
  const ExperimentConfig c =
      load_experiment_config(std::filesystem::path(CVARL_SOURCE_DIR) / "configs/paper.toml");
  const SysidConfig sy;
  EXPECT_EQ(c.sysid.estimate_trials, sy.estimate_trials);
  EXPECT_EQ(c.sysid.max_lag, sy.max_lag);
  EXPECT_EQ(c.sysid.max_order, sy.max_order);
  const LearnConfig l;
  EXPECT_EQ(c.learn.gamma, l.gamma);
  EXPECT_EQ(c.learn.explore_real, l.explore_real);
  EXPECT_EQ(c.learn.bins, l.bins);
  EXPECT_EQ(c.learn.min_autocorrelation, l.min_autocorrelation);
  EXPECT_EQ(c.learn.goal_axes, l.goal_axes);
  EXPECT_EQ(c.learn.max_hold, l.max_hold);
  EXPECT_EQ(c.learn.margin, l.margin);
  EXPECT_EQ(c.learn.margin_relative, l.margin_relative);
  EXPECT_EQ(c.learn.lambda, l.lambda);
  EXPECT_EQ(c.learn.relearn_lambda, l.relearn_lambda);
  EXPECT_EQ(c.learn.real_lookahead, l.real_lookahead);
  EXPECT_EQ(c.learn.transfer, l.transfer);
  const ScheduleConfig sc;
  EXPECT_EQ(c.schedule.passer_trials, sc.passer_trials);
  EXPECT_EQ(c.schedule.shooter_trials, sc.shooter_trials);
  EXPECT_EQ(c.schedule.curve_window, sc.curve_window);
  EXPECT_EQ(c.schedule.relearn_trials, sc.relearn_trials);
  EXPECT_EQ(c.schedule.restarts, sc.restarts);
  EXPECT_EQ(c.schedule.restart_trials, sc.restart_trials);
  EXPECT_EQ(c.schedule.passer_again_trials, sc.passer_again_trials);
  EXPECT_EQ(c.schedule.real_passer_after_pass, sc.real_passer_after_pass);
  const EvaluationConfig ev;
  EXPECT_EQ(c.evaluation.sim_trials, ev.sim_trials);
  EXPECT_EQ(c.evaluation.real_before_trials, ev.real_before_trials);
  EXPECT_EQ(c.evaluation.real_after_trials, ev.real_after_trials);
  const BaselinesConfig bl;
  EXPECT_EQ(c.baselines.methods, bl.methods);
  EXPECT_EQ(c.baselines.window, bl.window);
}

// The real world's passer backs off after its pass with "back" only; the
// simulation's plays on.
TEST(ExperimentConfig, OnlyTheRealPasserBacksOff) {
  toml::table root = tiny_table();
  ExperimentConfig c = experiment_config_from_toml(root, "x.toml");
  ASSERT_EQ(c.schedule.real_passer_after_pass, "back");
  EXPECT_FALSE(base_trial_options(c, 1, /*real=*/false).passer_stops_after_pass);
  EXPECT_TRUE(base_trial_options(c, 1, /*real=*/true).passer_stops_after_pass);
  EXPECT_EQ(base_trial_options(c, 1, /*real=*/true).passer_back_steps,
            c.schedule.passer_back_steps);
  c.schedule.real_passer_after_pass = "play";
  EXPECT_FALSE(base_trial_options(c, 1, /*real=*/true).passer_stops_after_pass);
}

// The protocol learns one shooter and at most one passer; goalkeepers are
// scripted. A world without a shooter, or with two, is refused by name.
TEST(ExperimentConfig, TheProtocolLearnsOneShooterAndScriptsTheKeepers) {
  TempDir dir;
  toml::table root = tiny_table();
  toml::array* robots = root["world"]["robots"].as_array();
  ASSERT_NE(robots, nullptr);
  toml::table keeper = *robots->get(1)->as_table();
  keeper.insert_or_assign("name", "keeper");
  keeper.insert_or_assign("role", "goalkeeper");
  keeper.insert_or_assign("start", toml::table{{"x", 1.7}, {"y", 0.0}, {"theta", 1.57}});
  robots->push_back(keeper);
  const ExperimentConfig c = experiment_config_from_toml(root, "x.toml");
  ASSERT_EQ(c.world.robots.size(), 3u);
  EXPECT_FALSE(is_scripted(c.world, 0));
  EXPECT_FALSE(is_scripted(c.world, 1));
  EXPECT_TRUE(is_scripted(c.world, 2));
  const std::vector<Behaviour> b = scene_behaviour(c.world, Behaviour::Random);
  EXPECT_EQ(b, (std::vector<Behaviour>{Behaviour::Random, Behaviour::Random,
                                       Behaviour::Scripted}));

  robots->get(0)->as_table()->insert_or_assign("role", "shooter");
  std::string msg = load_error(dir, root);
  EXPECT_NE(msg.find("world.robots: the experiment learns one shooter and has 2"),
            std::string::npos)
      << msg;
  robots->get(0)->as_table()->insert_or_assign("role", "goalkeeper");
  robots->get(1)->as_table()->insert_or_assign("role", "passer");
  msg = load_error(dir, root);
  EXPECT_NE(msg.find("world.robots: the experiment needs a robot with role \"shooter\""),
            std::string::npos)
      << msg;
}

// The scenes beyond the paper load: two against one, and a shooter against
// the keeper with no passer.
TEST(ExperimentConfig, TheKeeperScenesLoad) {
  const std::filesystem::path configs = std::filesystem::path(CVARL_SOURCE_DIR) / "configs";
  const ExperimentConfig two = load_experiment_config(configs / "two-vs-one.toml");
  ASSERT_EQ(two.world.robots.size(), 3u);
  EXPECT_EQ(two.world.robots[2].role, world::Role::Goalkeeper);
  EXPECT_DOUBLE_EQ(two.world.robots[2].top_speed, 0.5 * two.world.robots[1].top_speed);
  const ExperimentConfig one = load_experiment_config(configs / "keeper.toml");
  ASSERT_EQ(one.world.robots.size(), 2u);
  EXPECT_EQ(one.world.robot_index(world::Role::Passer), -1);
  EXPECT_EQ(one.world.robot_index(world::Role::Goalkeeper), 1);
}

TEST(ExperimentConfig, SectionThatIsNotATableIsAnError) {
  TempDir dir;
  toml::table root = tiny_table();
  root.insert_or_assign("learn", 3);
  std::string path;
  const std::string msg = load_error(dir, root, &path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("learn"), std::string::npos) << msg;
}

TEST(ExperimentConfig, UnknownKeyInWorldIsAnError) {
  TempDir dir;
  toml::table root = tiny_table();
  root["world"].as_table()->insert_or_assign("step_limt", 10);
  std::string path;
  const std::string msg = load_error(dir, root, &path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("world.step_limt"), std::string::npos) << msg;
}

// config.h: "Every key is checked: unknown keys and bad values are InputError
// naming the key", [real] included, whatever --world a run uses later.
TEST(ExperimentConfig, UnknownKeyInRealIsAnErrorAtLoad) {
  TempDir dir;
  toml::table root = tiny_table();
  root["real"].as_table()->insert_or_assign("motor_gian", toml::array{1.0, 1.0});
  std::string path;
  const std::string msg = load_error(dir, root, &path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("real.motor_gian"), std::string::npos) << msg;
}

TEST(ExperimentConfig, MissingFileNamesTheFile) {
  TempDir dir;
  const auto path = dir.path() / "no_such.toml";
  try {
    load_experiment_config(path);
    FAIL() << "loaded a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(ExperimentConfig, SyntaxErrorNamesFileAndLine) {
  TempDir dir;
  const auto path = dir.write("bad.toml", "[learn]\ngamma = 0.9\nbins = = 3\n");
  try {
    load_experiment_config(path);
    FAIL() << "loaded a broken file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":3"), std::string::npos) << e.what();
  }
}

TEST(ExperimentConfig, ValidConfigLoadsTheGivenValues) {
  TempDir dir;
  toml::table root = tiny_table();
  set_table(root, "learn", toml::table{{"gamma", 0.9}, {"bins", 4}, {"explore_real", 0.25}});
  root["world"].as_table()->insert_or_assign("step_limit", 321);
  const auto path = dir.write("config.toml", root);
  const ExperimentConfig c = load_experiment_config(path);
  EXPECT_EQ(c.source, path.string());
  EXPECT_EQ(c.sysid.estimate_trials, 8);
  EXPECT_EQ(c.sysid.max_lag, 3);
  EXPECT_EQ(c.sysid.max_order, 4);
  EXPECT_DOUBLE_EQ(c.learn.gamma, 0.9);
  EXPECT_EQ(c.learn.bins, 4);
  EXPECT_DOUBLE_EQ(c.learn.explore_real, 0.25);
  EXPECT_EQ(c.learn.max_hold, LearnConfig{}.max_hold);
  EXPECT_EQ(c.schedule.passer_trials, 12);
  EXPECT_EQ(c.schedule.shooter_trials, 12);
  EXPECT_EQ(c.schedule.curve_window, 4);
  EXPECT_EQ(c.schedule.relearn_trials, 2);
  EXPECT_EQ(c.evaluation.sim_trials, 6);
  EXPECT_EQ(c.evaluation.real_before_trials, 3);
  EXPECT_EQ(c.evaluation.real_after_trials, 2);
  EXPECT_EQ(c.baselines.methods, std::vector<std::string>{"random"});
  EXPECT_EQ(c.world.step_limit, 321);
  ASSERT_EQ(c.world.robots.size(), 2u);
  EXPECT_EQ(c.world.robots[0].name, "passer");
  EXPECT_EQ(c.world.robots[1].name, "shooter");
  EXPECT_NE(c.raw.get("real"), nullptr);
}

}  // namespace
}  // namespace cvarl::experiment
