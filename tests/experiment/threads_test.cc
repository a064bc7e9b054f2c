// run_simulation (experiment/protocol.h) on several threads: the CVA robots
// and every baseline learn and are evaluated in parallel, and the learned
// agents, evaluations and curves are the same as on one thread; with
// checkpoints written from several threads at once, a run stopped after a
// checkpoint and resumed gives the same again.
#include <gtest/gtest.h>

#include <string>

#include "cvarl/experiment/checkpoint.h"
#include "cvarl/experiment/protocol.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

// The tiny config with every baseline, so that there are five methods to share out.
ExperimentConfig all_methods_config() {
  toml::table root = testing::tiny_table();
  root["world"].as_table()->insert_or_assign("step_limit", 300);
  root.insert_or_assign(
      "baselines", toml::table{{"methods", toml::array{"raw", "window", "true_state", "random"}},
                               {"window", 2}});
  return experiment_config_from_toml(root, "tiny.toml");
}

// Everything a method's result holds, in one string.
std::string text(const MethodResult& m) {
  std::string s = m.method + "\n" + to_json(m.evaluation).dump() + "\n";
  for (const auto& a : m.agents) s += a.dump() + "\n";
  for (const auto& n : m.agent_notes) s += n + "\n";
  s += curves_csv(m.curves);
  s += std::to_string(m.samples.size()) + " samples";
  for (const auto& trial : m.samples) s += " " + std::to_string(trial.size());
  return s;
}

std::string text(const SimulationResult& r) {
  std::string s = text(r.cva);
  for (const auto& m : r.comparison) s += "\n---\n" + text(m);
  return s;
}

TEST(Threads, EveryThreadCountGivesTheSameMethodsAndAgents) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg = all_methods_config();
  const SimulationResult one = run_simulation(cfg, 3, no_checkpoint(), 1);
  ASSERT_EQ(one.comparison.size(), 4u);
  EXPECT_EQ(one.comparison[0].method, "raw");
  EXPECT_EQ(one.comparison[3].method, "random");
  ASSERT_TRUE(one.team.agents[0] != nullptr);  // the CVA team is kept for the real world
  const std::string expected = text(one);
  for (int threads : {2, 3, 5, 8}) {
    const SimulationResult r = run_simulation(cfg, 3, no_checkpoint(), threads);
    EXPECT_TRUE(text(r) == expected) << threads << " threads";
    ASSERT_EQ(r.team.agents.size(), one.team.agents.size());
    for (size_t i = 0; i < r.team.agents.size(); ++i) {
      EXPECT_EQ(r.team.agents[i]->to_json().dump(), one.team.agents[i]->to_json().dump());
    }
  }
  // The comparison is sensitive at all: another seed gives other results.
  EXPECT_NE(text(run_simulation(cfg, 4, no_checkpoint(), 2)), expected);
}

TEST(Threads, CheckpointsFromSeveralThreadsResumeToTheSameResults) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg = all_methods_config();
  const std::string expected = text(run_simulation(cfg, 3, no_checkpoint(), 1));
  for (int stop : {3, 12, 25}) {
    testing::TempDir dir;
    CheckpointOptions o;
    o.every_sim = 2;  // many partial saves, from every lane
    o.stop_after = stop;
    {
      auto ck = Checkpoint::create(dir.path() / "checkpoint", {{"test", 1}}, o);
      // The stop is thrown on whichever lane writes the stop-th checkpoint.
      EXPECT_THROW(run_simulation(cfg, 3, *ck, 3), CheckpointStop) << stop;
    }
    o.stop_after = 0;
    auto ck = Checkpoint::open(dir.path() / "checkpoint", o);
    EXPECT_GE(ck->total_written(), stop);
    EXPECT_TRUE(text(run_simulation(cfg, 3, *ck, 3)) == expected)
        << "stopped after checkpoint " << stop;
    EXPECT_TRUE(ck->finished("random.evaluation"));
    EXPECT_TRUE(ck->finished("cva.evaluation"));
  }
}

}  // namespace
}  // namespace cvarl::experiment
