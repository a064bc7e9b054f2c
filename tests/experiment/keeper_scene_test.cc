// The protocol with a scripted goalkeeper (configs/two-vs-one.toml,
// configs/keeper.toml) cut to a few trials: the keeper models nothing and
// learns nothing, the attackers model it, and it plays its scripted policy
// in every phase, the estimating phase included.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "cvarl/env/keeper_policy.h"
#include "cvarl/experiment/protocol.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

ExperimentConfig tiny_scene(const std::string& name) {
  toml::table root =
      testing::tiny_table_from(std::filesystem::path(CVARL_SOURCE_DIR) / "configs" / name);
  root["world"].as_table()->insert_or_assign("step_limit", 300);
  return experiment_config_from_toml(root, name);
}

// Every recorded step of robot `robot` is the scripted keeper's action.
int steps_off_script(const world::WorldSpec& spec, const std::vector<TrialRecord>& trials,
                     int robot) {
  const env::KeeperPolicy keeper(spec);
  int off = 0;
  for (const auto& trial : trials) {
    for (const auto& step : trial) {
      if (!(keeper.act(step.state, robot) == step.actions[static_cast<size_t>(robot)])) ++off;
    }
  }
  return off;
}

TEST(KeeperScene, TwoAgainstOneModelsTheKeeperAndScriptsIt) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg = tiny_scene("two-vs-one.toml");
  const int keeper = cfg.world.robot_index(world::Role::Goalkeeper);
  ASSERT_EQ(keeper, 2);
  const SimulationResult r = run_simulation(cfg, 3);

  // Models: the passer's of the ball and both robots, the shooter's of the
  // ball, the goal and both robots; none of the keeper's.
  std::set<std::pair<std::string, std::string>> pairs;
  for (const Table1Row& row : r.identification.rows) pairs.insert({row.observer, row.target});
  const std::set<std::pair<std::string, std::string>> want = {
      {"passer", "ball"},    {"passer", "shooter"}, {"passer", "keeper"}, {"shooter", "ball"},
      {"shooter", "goal"},   {"shooter", "passer"}, {"shooter", "keeper"}};
  EXPECT_EQ(pairs, want);
  EXPECT_EQ(r.identification.rows.size(), want.size());
  ASSERT_EQ(r.identification.models.size(), 3u);
  EXPECT_TRUE(r.identification.models[2].empty());

  // Agents for the attackers, none for the keeper.
  ASSERT_EQ(r.team.agents.size(), 3u);
  EXPECT_NE(r.team.agents[0], nullptr);
  EXPECT_NE(r.team.agents[1], nullptr);
  EXPECT_EQ(r.team.agents[2], nullptr);
  ASSERT_EQ(r.cva.agent_notes.size(), 3u);
  EXPECT_EQ(r.cva.agent_notes[2], "scripted");
  EXPECT_TRUE(r.cva.agents[2].is_null());

  // The keeper played its script in the estimating phase and the evaluation,
  // and it moved there (it is not standing still).
  ASSERT_FALSE(r.estimate_data.empty());
  EXPECT_EQ(steps_off_script(cfg.world, r.estimate_data, keeper), 0);
  ASSERT_FALSE(r.cva.samples.empty());
  EXPECT_EQ(steps_off_script(cfg.world, r.cva.samples, keeper), 0);
  double travelled = 0;
  for (const auto& trial : r.estimate_data) {
    for (size_t t = 1; t < trial.size(); ++t) {
      travelled += std::abs(trial[t].state.robots[2].pose.y - trial[t - 1].state.robots[2].pose.y);
    }
  }
  EXPECT_GT(travelled, 1.0);
}

TEST(KeeperScene, AShooterAloneAgainstTheKeeperHasOnlyItsTurn) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg = tiny_scene("keeper.toml");
  const SimulationResult a = run_simulation(cfg, 5);
  ASSERT_FALSE(a.cva.curves.empty());
  for (const Curve& c : a.cva.curves) EXPECT_EQ(c.phase.rfind("shooter", 0), 0u) << c.phase;
  EXPECT_EQ(a.cva.evaluation.trials, cfg.evaluation.sim_trials);
  EXPECT_EQ(a.cva.evaluation.pass_success, 0);
  ASSERT_EQ(a.identification.models.size(), 2u);
  EXPECT_EQ(a.identification.models[0].size(), 3u);  // the ball, the goal, the keeper
  EXPECT_TRUE(a.identification.models[1].empty());
  // The keeper is one more robot to the shooter: its collision module reads
  // the keeper's segment, its task module the ball's (docs/protocol.md).
  const std::vector<Segment>& segs = a.team.sources[0]->segments();
  ASSERT_EQ(segs.size(), 3u);
  ASSERT_EQ(segs[2].target, "keeper");
  auto targets_read = [&](const nlohmann::json& module) {
    std::set<std::string> read;
    for (int d : module["dims"].get<std::vector<int>>()) {
      for (const Segment& s : segs) {
        if (d >= s.offset && d < s.offset + s.size) read.insert(s.target);
      }
    }
    return read;
  };
  const nlohmann::json& modules = a.cva.agents[0]["modules"];
  ASSERT_EQ(modules.size(), 2u);
  EXPECT_EQ(modules[0]["name"], "shoot");
  EXPECT_EQ(targets_read(modules[0]).count("keeper"), 0u);
  EXPECT_EQ(targets_read(modules[0]).count("ball"), 1u);
  EXPECT_EQ(targets_read(modules[1]), std::set<std::string>{"keeper"});
  // The same seed gives the same learned shooter.
  const SimulationResult b = run_simulation(cfg, 5);
  EXPECT_EQ(a.cva.agents[0].dump(), b.cva.agents[0].dump());
}

}  // namespace
}  // namespace cvarl::experiment
