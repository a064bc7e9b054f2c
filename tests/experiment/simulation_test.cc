// run_simulation (experiment/protocol.h) on a config cut to a few trials:
// one identified model per observer-target pair, the learning curves of both
// robots, the evaluation of the configured size, and the same seed giving
// the same learned agents.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/results.h"
#include "cvarl/experiment/rollout.h"
#include "cvarl/experiment/sim_env.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

// The tiny config's table with trials cut at 300 steps.
toml::table tiny_root() {
  toml::table root = testing::tiny_table();
  root["world"].as_table()->insert_or_assign("step_limit", 300);
  return root;
}

ExperimentConfig tiny_config() { return experiment_config_from_toml(tiny_root(), "tiny.toml"); }

// A seed on which the tiny config's last passer changes the shooter's choice.
constexpr std::uint64_t kFinalChoiceSeed = 1;

std::string agents_text(const SimulationResult& r) {
  std::string s;
  for (const auto& a : r.cva.agents) s += a.dump() + "\n";
  return s;
}

TEST(Simulation, IdentifiesEveryPairLearnsBothRobotsAndEvaluates) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg = tiny_config();
  const SimulationResult r = run_simulation(cfg, 3);

  EXPECT_EQ(r.estimate_data.size(), static_cast<size_t>(cfg.sysid.estimate_trials));
  ASSERT_EQ(r.identification.models.size(), 2u);
  std::set<std::pair<std::string, std::string>> pairs;
  size_t row = 0;
  for (int robot = 0; robot < 2; ++robot) {
    const auto targets = modelled_targets(cfg.world, robot);
    ASSERT_EQ(r.identification.models[static_cast<size_t>(robot)].size(), targets.size());
    for (size_t k = 0; k < targets.size(); ++k, ++row) {
      ASSERT_LT(row, r.identification.rows.size());
      const Table1Row& t = r.identification.rows[row];
      const sysid::Model& m = r.identification.models[static_cast<size_t>(robot)][k];
      EXPECT_EQ(t.phase, "simulation");
      EXPECT_EQ(t.observer, cfg.world.robots[static_cast<size_t>(robot)].name);
      EXPECT_EQ(t.target, target_name(cfg.world, robot, targets[k]));
      EXPECT_EQ(t.n, m.n);
      EXPECT_EQ(t.l, m.l);
      EXPECT_GE(t.n, 1);
      EXPECT_LE(t.n, cfg.sysid.max_order);
      EXPECT_GE(t.l, 1);
      EXPECT_LE(t.l, cfg.sysid.max_lag);
      EXPECT_TRUE(std::isfinite(t.log_det_R) && std::isfinite(t.aic));
      EXPECT_FALSE(t.candidates.empty());
      EXPECT_EQ(m.q, targets[k] == 0 ? 4 : (targets[k] == 1 ? 11 : 5));
      EXPECT_TRUE(m.A.allFinite() && m.C.allFinite() && m.K.allFinite());
      pairs.insert({t.observer, t.target});
    }
  }
  EXPECT_EQ(r.identification.rows.size(), 5u);
  EXPECT_EQ(pairs.size(), 5u);

  EXPECT_EQ(r.cva.method, "cva");
  EXPECT_EQ(r.cva.evaluation.trials, cfg.evaluation.sim_trials);
  ASSERT_EQ(r.team.agents.size(), 2u);
  for (const auto& a : r.team.agents) EXPECT_NE(a, nullptr);
  ASSERT_EQ(r.cva.agents.size(), 2u);
  for (const auto& a : r.cva.agents) EXPECT_EQ(a.value("coordinated", false), true) << a.dump();
  // Per robot and metric, one point per curve_window trials of its phase.
  int passer_points = -1, shooter_points = -1;
  for (const auto& c : r.cva.curves) {
    if (c.metric != "pass_success") continue;
    if (c.phase == "passer") passer_points = static_cast<int>(c.values.size());
    if (c.phase == "shooter") shooter_points = static_cast<int>(c.values.size());
  }
  EXPECT_EQ(passer_points, cfg.schedule.passer_trials / cfg.schedule.curve_window);
  EXPECT_EQ(shooter_points, cfg.schedule.shooter_trials / cfg.schedule.curve_window);

  ASSERT_EQ(r.comparison.size(), 1u);
  EXPECT_EQ(r.comparison[0].method, "random");
  EXPECT_EQ(r.comparison[0].evaluation.trials, cfg.evaluation.sim_trials);
  EXPECT_TRUE(r.comparison[0].curves.empty()) << "the random policy does not learn";
}

TEST(Simulation, SameSeedSameAgentsOtherSeedOtherAgents) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg = tiny_config();
  const SimulationResult a = run_simulation(cfg, 4), b = run_simulation(cfg, 4),
                         c = run_simulation(cfg, 5);
  EXPECT_EQ(agents_text(a), agents_text(b));
  EXPECT_EQ(to_json(a.cva.evaluation), to_json(b.cva.evaluation));
  for (size_t k = 0; k < a.identification.rows.size(); ++k) {
    EXPECT_EQ(to_json(a.identification.rows[k], true), to_json(b.identification.rows[k], true));
  }
  EXPECT_NE(agents_text(a), agents_text(c));
}

// [schedule] restarts: each robot's turn is learned three times from the
// same untrained agent; the learner with the best validation score goes on
// (the first on a tie), its score docked restart_collision_weight per trial
// with a collision; learner 0 is exactly the single-learner run.
TEST(Simulation, RestartsKeepTheLearnerWithTheBestValidation) {
  testing::QuietProgress quiet;
  const ExperimentConfig one = tiny_config();
  toml::table root = tiny_root();
  root["schedule"].as_table()->insert_or_assign("restarts", 3);
  root["schedule"].as_table()->insert_or_assign("restart_trials", 5);
  const ExperimentConfig three = experiment_config_from_toml(root, "tiny.toml");
  const SimulationResult a = run_simulation(one, 4);
  const SimulationResult b = run_simulation(three, 4);
  EXPECT_TRUE(a.cva.restarts.empty());
  ASSERT_EQ(b.cva.restarts.size(), 6u);
  ASSERT_EQ(b.comparison.size(), 1u);  // random: nothing learns
  EXPECT_TRUE(b.comparison[0].restarts.empty());
  const int passer = one.world.robot_index(world::Role::Passer);
  int collided = 0;  // validation trials with a collision: the weight matters
  for (int robot = 0; robot < 2; ++robot) {
    const std::string name = robot == passer ? "passer" : "shooter";
    int best = -1;
    double best_score = 0;
    for (size_t k = 0; k < 3; ++k) {
      const RestartResult& r = b.cva.restarts[(robot == passer ? 0 : 3) + k];
      EXPECT_EQ(r.robot, name);
      EXPECT_EQ(r.learner, static_cast<int>(k));
      EXPECT_EQ(r.validation.trials, 5);
      const int task = name == "shooter" ? r.validation.shoot_success : r.validation.pass_success;
      EXPECT_DOUBLE_EQ(r.score, task - 2.0 * r.validation.collisions);  // the weight
      collided += r.validation.collisions;
      if (best < 0 || r.score > best_score) {
        best = static_cast<int>(k);
        best_score = r.score;
      }
    }
    // The passer's turn comes first: learner 0 of it is the single
    // learner's passer, byte for byte, and any other learner is not.
    if (name == "passer") {
      const bool same =
          a.cva.agents[static_cast<size_t>(robot)] == b.cva.agents[static_cast<size_t>(robot)];
      EXPECT_EQ(same, best == 0) << "best passer learner " << best;
    }
  }
  EXPECT_GT(collided, 0) << "no validation collided: the weight is not tested";
  // The same seed gives the same choice and agents.
  const SimulationResult c = run_simulation(three, 4);
  EXPECT_EQ(agents_text(b), agents_text(c));
}

// With restarts and a second turn for the passer, every shooter learner is
// validated again with the last passer, and the best by the sum of both of
// its validation scores goes on (a tie keeps the turn's own choice); nothing
// before it changes. Without a second turn the turn's own choice goes on.
TEST(Simulation, TheShooterIsChosenOverBothValidationsAfterThePassersSecondTurn) {
  testing::QuietProgress quiet;
  toml::table root = tiny_root();
  testing::square_corners(root);
  root["schedule"].as_table()->insert_or_assign("restarts", 3);
  root["schedule"].as_table()->insert_or_assign("restart_trials", 6);
  const ExperimentConfig once = experiment_config_from_toml(root, "tiny.toml");
  root["schedule"].as_table()->insert_or_assign("passer_again_trials", 8);
  const ExperimentConfig again = experiment_config_from_toml(root, "tiny.toml");
  const std::uint64_t seed = kFinalChoiceSeed;
  const SimulationResult a = run_simulation(once, seed);
  const SimulationResult b = run_simulation(again, seed);
  const size_t shooter = static_cast<size_t>(once.world.robot_index(world::Role::Shooter));

  // passer x3, shooter x3; then passer_again x3 and shooter_final x3.
  ASSERT_EQ(a.cva.restarts.size(), 6u);
  ASSERT_EQ(b.cva.restarts.size(), 12u);
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(a.cva.restarts[k].robot, b.cva.restarts[k].robot);
    EXPECT_EQ(a.cva.restarts[k].score, b.cva.restarts[k].score) << k;
  }
  int chosen = -1;  // the turn's own choice, as in run_simulation
  for (int k = 0; k < 3; ++k) {
    if (chosen < 0 || a.cva.restarts[3 + k].score > a.cva.restarts[3 + chosen].score) chosen = k;
  }
  int pooled = chosen;
  auto both = [&](int k) {
    return b.cva.restarts[3 + static_cast<size_t>(k)].score +
           b.cva.restarts[9 + static_cast<size_t>(k)].score;
  };
  for (int k = 0; k < 3; ++k) {
    const RestartResult& r = b.cva.restarts[9 + static_cast<size_t>(k)];
    EXPECT_EQ(r.robot, "shooter_final");
    EXPECT_EQ(r.learner, k);
    EXPECT_EQ(r.validation.trials, 6);
    EXPECT_DOUBLE_EQ(r.score, r.validation.shoot_success - 2.0 * r.validation.collisions);
    if (both(k) > both(pooled)) pooled = k;
  }
  // The shooter does not learn in the passer's second turn: the run without
  // it has learner `chosen`, and this one has learner `pooled`.
  ASSERT_NE(pooled, chosen) << "seed " << seed << " does not change the choice";
  EXPECT_NE(a.cva.agents[shooter], b.cva.agents[shooter]);
  bool curves_differ = false;  // the chosen learner's curves
  for (size_t k = 0; k < a.cva.curves.size() && k < b.cva.curves.size(); ++k) {
    if (a.cva.curves[k].phase == "shooter")
      curves_differ |= a.cva.curves[k].values != b.cva.curves[k].values;
  }
  EXPECT_TRUE(curves_differ);
  const SimulationResult c = run_simulation(again, seed);
  EXPECT_EQ(agents_text(b), agents_text(c));
}

// [schedule] passer_again_trials: after the shooter's turn the passer
// learns again (its modules too), the shooter as it was.
TEST(Simulation, ThePassersSecondTurnComesAfterTheShootersAndLeavesTheShooterAlone) {
  testing::QuietProgress quiet;
  const ExperimentConfig one = tiny_config();
  toml::table root = tiny_root();
  root["schedule"].as_table()->insert_or_assign("passer_again_trials", 8);
  const ExperimentConfig again = experiment_config_from_toml(root, "tiny.toml");
  const SimulationResult a = run_simulation(one, 4), b = run_simulation(again, 4);
  const size_t passer = static_cast<size_t>(one.world.robot_index(world::Role::Passer));
  const size_t shooter = static_cast<size_t>(one.world.robot_index(world::Role::Shooter));
  EXPECT_EQ(a.cva.agents[shooter], b.cva.agents[shooter]);
  EXPECT_NE(a.cva.agents[passer], b.cva.agents[passer]);
  EXPECT_FALSE(a.cva.agents[passer].contains("modules_learn"));
  EXPECT_EQ(b.cva.agents[passer].value("modules_learn", false), true);
  int points = 0;
  for (const auto& c : b.cva.curves) {
    if (c.phase == "passer_again" && c.metric == "pass_success") {
      points = static_cast<int>(c.values.size());
    }
  }
  EXPECT_EQ(points, 8 / one.schedule.curve_window);

  const TrialOptions o = base_trial_options(again, 7);
  EXPECT_FALSE(o.passer_stops_after_pass);  // the simulation's passer plays on
  EXPECT_EQ(o.run_seed, 7u);
  EXPECT_EQ(o.max_hold, again.learn.max_hold);
  EXPECT_EQ(o.gamma, again.learn.gamma);
}

// Data too short for max_lag (a short real-world run, a target rarely in
// view): the history length is searched only as far as the pair's data
// supports, and still every pair gets a model; with no data at all the
// error names the phase and the pair.
TEST(Simulation, ShortDataLowersTheSearchedHistoryLengthPerPair) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg = tiny_config();
  auto env = make_sim_env(cfg.world);
  const std::vector<TrialRecord> data = record_random_trials(*env, 2, 9, 1, 8, "random");
  SysidConfig sc = cfg.sysid;
  sc.max_lag = 30;  // far beyond two trials
  sc.max_order = 3;
  const Identification id = identify_all(cfg.world, data, sc, "real");
  ASSERT_EQ(id.rows.size(), 5u);
  for (const auto& row : id.rows) {
    int searched = 0;
    for (const auto& c : row.candidates) searched = std::max(searched, c.l);
    EXPECT_GE(searched, 1) << row.observer << "-" << row.target;
    EXPECT_LT(searched, 30) << row.observer << "-" << row.target;
    EXPECT_LE(row.l, searched);
  }
  try {
    identify_all(cfg.world, std::vector<TrialRecord>(1), sc, "real");
    FAIL() << "identified from no data";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("real: identify passer-", 0), 0u) << msg;
  }
}

}  // namespace
}  // namespace cvarl::experiment
