// `cvarl summarize`'s figures: the mean and standard error over runs, the
// pairing by seed, and the inputs it refuses.
#include "cvarl/report/seed_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cvarl/core/error.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A run directory holding only results.json: seed, the simulation's
// evaluation and, when after_shots >= 0, Table 2.
fs::path run(const fs::path& root, const std::string& name, int seed, int after_shots,
             int after_collisions = 5, int sim_shots = 80) {
  json r = testing::minimal_results_json();
  r["seed"] = seed;
  r["evaluation"]["sim"] = testing::batch_json(100, sim_shots, 98, 50, 6, 150);
  if (after_shots >= 0) {
    r["table2"] = {{"before", testing::batch_json(100, 60, 96, 30, 14, 280)},
                   {"after", testing::batch_json(50, after_shots, 48, 20, after_collisions, 240)},
                   {"transfer", "keep"}};
  }
  fs::create_directories(root / name);
  std::ofstream(root / name / "results.json") << r.dump();
  return root / name;
}

TEST(SeedSummary, TheMeanAndItsStandardError) {
  const MeanSe m = mean_se({30, 33, 36});
  EXPECT_DOUBLE_EQ(m.mean, 33);
  EXPECT_NEAR(m.se, 3 / std::sqrt(3.0), 1e-12);  // sd 3 over sqrt(3) runs
  EXPECT_EQ(m.n, 3);
  EXPECT_DOUBLE_EQ(mean_se({5}).se, 0);
  EXPECT_EQ(mean_se({}).n, 0);
}

TEST(SeedSummary, Table2OverSeedsBesideThePaper) {
  const fs::path root = testing::scratch_root() / "summary_table2";
  fs::remove_all(root);
  const auto runs =
      load_summary_runs({run(root, "a", 1, 30), run(root, "b", 2, 33), run(root, "c", 3, 36)});
  const std::string md = summary_markdown(runs);
  EXPECT_NE(md.find("3 runs, seeds 1-3"), std::string::npos) << md;
  EXPECT_NE(md.find("| success of shooting | 60.0 ± 0.0 | 33.0 ± 1.7 | 57 | 32 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| number of collisions | 14.0 ± 0.0 | 5.0 ± 0.0 | 25 | 6 |"),
            std::string::npos)
      << md;
  // Clean passes beside the passes; the paper has none.
  EXPECT_NE(md.find("| success of passing | 96.0 ± 0.0 | 48.0 ± 0.0 | 30 | 22 |\n"
                    "| clean passes | 30.0 ± 0.0 | 20.0 ± 0.0 | - | - |\n"),
            std::string::npos)
      << md;
  // Per trial: 33 of 50 after, 60 of 100 before.
  EXPECT_NE(md.find("shooting 66.0 % against 60.0 %"), std::string::npos) << md;
  EXPECT_NE(md.find("clean passes 40.0 % against 30.0 %"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | b | 60, 96, 30, 14 | 33, 48, 20, 5, 240 | 80, 6 |"), std::string::npos)
      << md;
}

TEST(SeedSummary, DifferencesArePairedBySeed) {
  const fs::path root = testing::scratch_root() / "summary_paired";
  fs::remove_all(root);
  const auto runs = load_summary_runs(
      {run(root, "a1", 1, 30, 4), run(root, "a2", 2, 34, 6), run(root, "a5", 5, 50)});
  // Seeds 1 and 2 in common: +2 and +4 shots, -1 and -1 collisions; seeds 3
  // and 5 are left out.
  const auto against = load_summary_runs(
      {run(root, "b1", 1, 28, 5), run(root, "b2", 2, 30, 7), run(root, "b3", 3, 10)});
  const std::string md = summary_markdown(runs, against);
  EXPECT_NE(md.find("2 seeds in common: 1, 2"), std::string::npos) << md;
  EXPECT_NE(md.find("| after: shots | 32.0 | 29.0 | +3.0 ± 1.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| after: collisions | 5.0 | 6.0 | -1.0 ± 0.0 |"), std::string::npos) << md;
  const auto disjoint = load_summary_runs({run(root, "b9", 9, 30)});
  EXPECT_THROW(summary_markdown(runs, disjoint), InputError);
}

TEST(SeedSummary, SimulationRunsGiveTheEvaluationAlone) {
  const fs::path root = testing::scratch_root() / "summary_sim";
  fs::remove_all(root);
  const auto runs = load_summary_runs({run(root, "a", 1, -1, 0, 70), run(root, "b", 2, -1, 0, 90)});
  const std::string md = summary_markdown(runs);
  EXPECT_EQ(md.find("Table 2"), std::string::npos) << md;
  EXPECT_NE(md.find("shooting 80.0 ± 10.0"), std::string::npos) << md;
  EXPECT_NE(md.find("clean passes 50.0 ± 0.0"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | a | 70, 98, 50, 6, 150 |"), std::string::npos) << md;
}

TEST(SeedSummary, MixedOrRepeatedRunsAreInputErrors) {
  const fs::path root = testing::scratch_root() / "summary_bad";
  fs::remove_all(root);
  auto message = [](const std::vector<fs::path>& dirs) {
    try {
      load_summary_runs(dirs);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const fs::path a = run(root, "a", 1, 30), twin = run(root, "twin", 1, 31);
  EXPECT_NE(message({a, twin}).find("seed 1 appears twice"), std::string::npos);
  const fs::path sim = run(root, "sim", 2, -1);
  EXPECT_NE(message({a, sim}).find("real-environment results"), std::string::npos);
  EXPECT_NE(message({a, root / "nope"}).find("nope"), std::string::npos);
  // A batch of another size: a different protocol.
  json r = json::parse(std::ifstream(a / "results.json"));
  r["seed"] = 3;
  r["table2"]["after"]["trials"] = 49;
  r["table2"]["after"]["endings"]["no_pass"] =
      r["table2"]["after"]["endings"]["no_pass"].get<int>() - 1;
  fs::create_directories(root / "short");
  std::ofstream(root / "short" / "results.json") << r.dump();
  EXPECT_NE(message({a, root / "short"}).find("after batch has 49 trials"), std::string::npos)
      << message({a, root / "short"});
}

}  // namespace
}  // namespace cvarl::report
