// Agent::transfer (the real environment's step from the simulation's agents
// to re-identified states): carried to the same state layout, a learned
// modular agent must act exactly as before on every sample, including the
// combined states it re-learned in the coordination stage, and its
// re-learned rows keep their values and visit counts.
#include <gtest/gtest.h>

#include <random>

#include "cvarl/experiment/protocol.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

TEST(AgentTransfer, ToTheSameLayoutKeepsEveryGreedyActionAndTheReLearnedRows) {
  testing::QuietProgress quiet;
  toml::table root = testing::tiny_table();
  testing::square_corners(root);
  testing::set_table(root, "schedule",
                     toml::table{{"passer_trials", 30},
                                 {"shooter_trials", 30},
                                 {"curve_window", 5},
                                 {"relearn_trials", 2},
                                 {"restarts", 1},
                                 {"passer_again_trials", 0}});
  const ExperimentConfig cfg = experiment_config_from_toml(root, "tiny.toml");
  SimulationResult sim = run_simulation(cfg, 3);
  int relearned_rows = 0;
  for (size_t r = 0; r < sim.team.agents.size(); ++r) {
    const Agent& a = *sim.team.agents[r];
    const Eigen::MatrixXd states =
        replay_states(*sim.team.sources[r], static_cast<int>(r), sim.estimate_data);
    auto b = a.transfer(sim.team.sources[r]->segments(), states, states, cfg.learn);
    const nlohmann::json ja = a.to_json(), jb = b->to_json();
    ASSERT_TRUE(ja.at("coordinated").get<bool>());
    EXPECT_EQ(jb.at("coordinated"), ja.at("coordinated"));
    EXPECT_EQ(jb.at("options").at("module_margins"), ja.at("options").at("module_margins"));
    // Every re-learned row that a sample maps to is carried over as it was.
    const auto& sa = ja.at("relearn").at("states");
    const auto& sb = jb.at("relearn").at("states");
    for (size_t k = 0; k < sb.size(); ++k) {
      size_t i = 0;
      while (i < sa.size() && sa[i] != sb[k]) ++i;
      ASSERT_LT(i, sa.size()) << "a re-learned state that the old agent did not have";
      EXPECT_EQ(jb["relearn"]["values"][k], ja["relearn"]["values"][i]);
      EXPECT_EQ(jb["relearn"]["visits"][k], ja["relearn"]["visits"][i]);
    }
    relearned_rows += static_cast<int>(sb.size());
    std::mt19937_64 ra(1), rb(1);
    int differ = 0;
    for (Eigen::Index t = 0; t < states.rows(); ++t) {
      const Eigen::VectorXd s = states.row(t).transpose();
      differ += a.key(s) != b->key(s) ? 1 : 0;
      differ += sim.team.agents[r]->act(s, ra, 0.0) != b->act(s, rb, 0.0) ? 1 : 0;
    }
    EXPECT_EQ(differ, 0) << "robot " << r;
  }
  EXPECT_GT(relearned_rows, 0) << "no sample reached a re-learned state: the test checks nothing";
}

}  // namespace
}  // namespace cvarl::experiment
