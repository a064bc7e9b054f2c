// `cvarl run` as a user runs it, on a config cut to a few trials: the same
// seed gives the same results.json bytes, the run directory holds what
// docs/formats.md lists, the transfer to the MuJoCo world writes both tables,
// and bad input exits 2 with one line on stderr and no results.
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "cli/cli_run.h"
#include "cvarl/experiment/config.h"
#include "cvarl/sysid/model.h"
#include "cli/tiny_config.h"

namespace {

namespace fs = std::filesystem;
using cvarl::testing::Outcome;
using cvarl::testing::slurp;
using nlohmann::json;

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

toml::table tiny_config() { return cvarl::testing::tiny_run_config(); }

class RunCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cvarl_run_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const toml::table& t) {
    std::ostringstream ss;
    ss << t << "\n";
    std::ofstream(dir_ / name) << ss.str();
    return dir_ / name;
  }
  Outcome run(const std::string& args) { return cvarl::testing::run_cvarl(args, dir_); }
  // Exit 2, one line on stderr in the documented form, no results.
  void expect_bad_input(const std::string& args, const fs::path& out, const std::string& names) {
    const Outcome r = run(args + " --out " + out.string());
    EXPECT_EQ(r.rc, 2) << args << "\n" << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("cvarl: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << "'" << names << "' not in: " << r.err;
    EXPECT_FALSE(fs::exists(out / "results.json"));
  }
  fs::path dir_;
};

void expect_evaluation(const json& e, int trials, const std::string& what) {
  ASSERT_TRUE(e.is_object()) << what;
  EXPECT_EQ(e.at("trials").get<int>(), trials) << what;
  for (const char* k : {"shoot_success", "pass_success", "collisions"}) {
    const int v = e.at(k).get<int>();
    EXPECT_GE(v, 0) << what << "." << k;
    EXPECT_LE(v, trials) << what << "." << k;
  }
  const double steps = e.at("avg_steps").get<double>();
  EXPECT_GE(steps, 1.0) << what;
  EXPECT_LE(steps, 300.0) << what;  // the tiny config's step limit
}

// The five observer-target rows of one phase, each with a sane fit.
void expect_table1(const json& table1, const std::string& phase) {
  std::multiset<std::pair<std::string, std::string>> pairs;
  for (const auto& row : table1) {
    if (row.at("phase") != phase) continue;
    pairs.insert({row.at("observer").get<std::string>(), row.at("target").get<std::string>()});
    EXPECT_GE(row.at("l").get<int>(), 1) << row.dump();
    EXPECT_LE(row.at("l").get<int>(), 3) << row.dump();  // sysid.max_lag
    EXPECT_GE(row.at("n").get<int>(), 1) << row.dump();
    EXPECT_LE(row.at("n").get<int>(), 4) << row.dump();  // sysid.max_order
    EXPECT_TRUE(std::isfinite(row.at("log_det_R").get<double>())) << row.dump();
    EXPECT_TRUE(std::isfinite(row.at("aic").get<double>())) << row.dump();
  }
  const std::multiset<std::pair<std::string, std::string>> want = {{"shooter", "ball"},
                                                                   {"shooter", "goal"},
                                                                   {"shooter", "passer"},
                                                                   {"passer", "ball"},
                                                                   {"passer", "shooter"}};
  EXPECT_EQ(pairs, want) << phase;
}

TEST_F(RunCli, SimRunIsByteIdenticalForASeedAndWritesTable1) {
  const fs::path cfg = write("tiny.toml", tiny_config());
  const std::string base = "-q run --world sim --config " + cfg.string();
  const Outcome a = run(base + " --seed 5 --out " + (dir_ / "a").string());
  ASSERT_EQ(a.rc, 0) << a.err;
  const Outcome b = run(base + " --seed 5 --out " + (dir_ / "b").string());
  ASSERT_EQ(b.rc, 0) << b.err;
  const Outcome c = run(base + " --seed 6 --out " + (dir_ / "c").string());
  ASSERT_EQ(c.rc, 0) << c.err;
  EXPECT_TRUE(a.out.empty()) << "stdout: " << a.out;

  const std::string ra = slurp(dir_ / "a" / "results.json");
  ASSERT_FALSE(ra.empty());
  EXPECT_EQ(ra, slurp(dir_ / "b" / "results.json")) << "same seed, different results.json";
  EXPECT_NE(ra, slurp(dir_ / "c" / "results.json")) << "another seed, the same results.json";
  EXPECT_EQ(slurp(dir_ / "a" / "curves.csv"), slurp(dir_ / "b" / "curves.csv"));

  const json r = json::parse(ra);
  EXPECT_EQ(r.at("seed").get<int>(), 5);
  ASSERT_TRUE(r.at("table1").is_array());
  EXPECT_EQ(r.at("table1").size(), 5u);
  expect_table1(r.at("table1"), "simulation");
  expect_evaluation(r.at("evaluation").at("sim"), 10, "evaluation.sim");
  expect_evaluation(r.at("comparison").at("cva"), 10, "comparison.cva");
  expect_evaluation(r.at("comparison").at("random"), 10, "comparison.random");
  EXPECT_FALSE(r.contains("table2")) << "--world sim wrote a real-world table";

  // Every table1 row's model file loads back with the same order.
  for (const auto& row : r.at("table1")) {
    const fs::path m = dir_ / "a" / "models" /
                       (row.at("observer").get<std::string>() + "_" +
                        row.at("target").get<std::string>() + "_simulation.json");
    ASSERT_TRUE(fs::exists(m)) << m;
    const cvarl::sysid::Model model = cvarl::sysid::load_model(m);
    EXPECT_EQ(model.n, row.at("n").get<int>()) << m;
    EXPECT_EQ(model.l, row.at("l").get<int>()) << m;
  }
  for (const char* agent : {"cva_passer.json", "cva_shooter.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / "a" / "agents" / agent)) << agent;
  }
  EXPECT_EQ(
      slurp(dir_ / "a" / "curves.csv").rfind("phase,metric,window_index,trial_end,value\n", 0), 0u);
  // The config written into the run directory loads back as the same config.
  const auto back = cvarl::experiment::load_experiment_config(dir_ / "a" / "config.toml");
  EXPECT_EQ(back.schedule.passer_trials, 30);
  EXPECT_EQ(back.evaluation.sim_trials, 10);
  EXPECT_EQ(back.world.step_limit, 300);
  EXPECT_TRUE(fs::exists(dir_ / "a" / "provenance.json"));
}

// [learn] transfer = "keep": the simulation's models keep making the state,
// so the real agents start as exact copies of the simulation's (agreement 1)
// with the simulation's quantisers; Table 1 still has the re-identified rows.
TEST_F(RunCli, KeepTransferReLearnsTheSimulationsOwnAgents) {
  toml::table root = tiny_config();
  root["learn"].as_table()->insert_or_assign("transfer", "keep");
  const fs::path cfg = write("keep.toml", root);
  const fs::path out = dir_ / "run";
  const Outcome r = run("-q run --world both --seed 3 --no-report --config " + cfg.string() +
                        " --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  const json res = json::parse(slurp(out / "results.json"));
  for (const char* robot : {"passer", "shooter"}) {
    EXPECT_EQ(res.at("transfer").at(robot).at("greedy_agreement").get<double>(), 1.0)
        << res.at("transfer").dump();
  }
  EXPECT_EQ(res.at("table1").size(), 10u);
  for (const char* robot : {"passer", "shooter"}) {
    const json sim = json::parse(slurp(out / "agents" / (std::string("cva_") + robot + ".json")));
    const json real = json::parse(slurp(out / "agents" / (std::string("real_") + robot + ".json")));
    for (size_t m = 0; m < sim.at("modules").size(); ++m) {
      EXPECT_EQ(real["modules"][m].at("quantiser"), sim["modules"][m].at("quantiser")) << robot;
      EXPECT_EQ(real["modules"][m].at("dims"), sim["modules"][m].at("dims")) << robot;
    }
  }
}

// A transfer run with a few trials completes and writes both tables.
// Renders the cameras headless (EGL or OSMesa on Mesa).
TEST_F(RunCli, TransferRunWritesBothTables) {
  // The re-identified models make the real states here, whatever
  // paper.toml's transfer (KeepTransferReLearnsTheSimulationsOwnAgents
  // covers "keep").
  toml::table root = tiny_config();
  root["learn"].as_table()->insert_or_assign("transfer", "mode");
  const fs::path cfg = write("tiny.toml", root);
  const fs::path out = dir_ / "run";
  const Outcome r =
      run("-q run --world both --seed 3 --config " + cfg.string() + " --out " + out.string());
  if (r.rc == 1) {
    FAIL() << "the real-world run failed (GL or MuJoCo?): " << r.err;
  }
  EXPECT_EQ(r.rc, 0) << r.err;
  // The tables are checked even when a later step (the report) failed.
  ASSERT_TRUE(fs::exists(out / "results.json")) << r.err;
  const json res = json::parse(slurp(out / "results.json"));
  ASSERT_TRUE(res.contains("table2")) << res.dump();
  expect_evaluation(res.at("table2").at("before"), 4, "table2.before");
  expect_evaluation(res.at("table2").at("after"), 3, "table2.after");
  EXPECT_EQ(res.at("evaluation").at("real"), res.at("table2").at("after"));
  EXPECT_EQ(res.at("table1").size(), 10u);
  expect_table1(res.at("table1"), "simulation");
  expect_table1(res.at("table1"), "real");

  // The swap check: each robot's own model against the other's, for the
  // ball and the other robot.
  const json& swap = res.at("swap");
  ASSERT_TRUE(swap.is_object());  // keyed by case, e.g. "shooter_with_passer_ball_model"
  EXPECT_EQ(swap.size(), 4u) << swap.dump();
  for (const auto& s : swap) {
    EXPECT_NE(s.at("user"), s.at("model_of")) << s.dump();
    const double own = s.at("own_one_step_mse").get<double>();
    const double other = s.at("swapped_one_step_mse").get<double>();
    EXPECT_TRUE(std::isfinite(own) && own >= 0) << s.dump();
    EXPECT_TRUE(std::isfinite(other) && other >= 0) << s.dump();
    // Per-output ratios: the mean cannot exceed the largest one.
    const double norm = s.at("normalised_ratio").get<double>();
    EXPECT_TRUE(std::isfinite(norm) && norm > 0) << s.dump();
    EXPECT_LE(norm, s.at("max_output_ratio").get<double>()) << s.dump();
    EXPECT_GE(s.at("free_run_ratio").get<double>(), 0.0) << s.dump();
  }
  // How faithfully the transferred agents act like the simulation's.
  const json& tc = res.at("transfer");
  for (const char* robot : {"passer", "shooter"}) {
    ASSERT_TRUE(tc.contains(robot)) << tc.dump();
    EXPECT_GT(tc[robot].at("samples").get<long>(), 0) << tc.dump();
    const double g = tc[robot].at("greedy_agreement").get<double>();
    EXPECT_TRUE(g >= 0.0 && g <= 1.0) << tc.dump();
  }
  for (const char* f : {"models/shooter_goal_real.json", "models/passer_shooter_real.json",
                        "agents/real_passer.json", "agents/real_shooter.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const std::string curves = slurp(out / "curves.csv");
  EXPECT_NE(curves.find("real:relearn_passer"), std::string::npos);
  EXPECT_NE(curves.find("real:relearn_shooter"), std::string::npos);
}

TEST_F(RunCli, MissingConfigExitsTwoWithOneLine) {
  expect_bad_input("run --world sim --config " + (dir_ / "nope.toml").string(), dir_ / "out",
                   "nope.toml");
}

TEST_F(RunCli, UnknownConfigKeyExitsTwoNamingTheKey) {
  toml::table t = tiny_config();
  t.insert_or_assign("learn", toml::table{{"gamma", 0.9}, {"gamma_decay", 0.5}});
  const fs::path cfg = write("bad.toml", t);
  expect_bad_input("run --world sim --config " + cfg.string(), dir_ / "out", "learn.gamma_decay");
  expect_bad_input("run --world sim --config " + cfg.string(), dir_ / "out", cfg.string());
}

TEST_F(RunCli, OutOfRangeValueExitsTwoNamingTheKey) {
  toml::table t = tiny_config();
  t.insert_or_assign("evaluation", toml::table{{"sim_trials", -3}});
  const fs::path cfg = write("bad.toml", t);
  expect_bad_input("run --world sim --config " + cfg.string(), dir_ / "out",
                   "evaluation.sim_trials");
}

TEST_F(RunCli, UnknownWorldFlagExitsTwo) {
  const fs::path cfg = write("tiny.toml", tiny_config());
  expect_bad_input("run --world moon --config " + cfg.string(), dir_ / "out", "--world");
}

// docs/formats.md: "Unknown keys anywhere are errors" -- in [real] too, also
// for a run that never reaches the real world.
TEST_F(RunCli, UnknownKeyInRealExitsTwoBeforeRunning) {
  toml::table t = tiny_config();
  t["real"].as_table()->insert_or_assign("latency_step", 2);
  const fs::path cfg = write("bad.toml", t);
  expect_bad_input("run --world sim --config " + cfg.string(), dir_ / "out", "real.latency_step");
}

}  // namespace
