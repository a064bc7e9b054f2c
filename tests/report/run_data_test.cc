#include "cvarl/report/run_data.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cvarl/core/error.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& results_json) {
  try {
    parse_results(results_json, "run/results.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunData, LoadsTheFixture) {
  const auto d = load_run(testing::make_fixture("load"));
  EXPECT_EQ(d.results.seed, 7u);
  ASSERT_EQ(d.results.table1.size(), 8u);
  EXPECT_EQ(d.results.table1[0].candidates.size(), 18u);
  ASSERT_TRUE(d.results.before.has_value());
  EXPECT_EQ(d.results.before->shoot_success, 40);
  EXPECT_EQ(d.results.before->endings, (std::vector<int>{40, 11, 3, 30, 9, 7}));
  EXPECT_TRUE(d.results.comparison.front().second.endings.empty());  // optional
  EXPECT_EQ(d.results.comparison.front().first, "cva");
  ASSERT_EQ(d.replays.size(), 2u);
  EXPECT_EQ(d.replays[0].name, "real_after_0");  // sorted by name
  EXPECT_EQ(d.replays[1].steps.size(), 40u);
  ASSERT_EQ(d.cameras.size(), 1u);
  EXPECT_EQ(d.cameras[0].frames.size(), 12u);
  EXPECT_EQ(d.curves.size(), 16u);
  EXPECT_EQ(d.curves[0].method, "cva");
  EXPECT_EQ(d.curves[0].stage, "passer");
  EXPECT_FALSE(d.provenance.is_null());
}

TEST(RunData, OptionalPartsMayBeMissing) {
  testing::FixtureOptions o;
  o.real = false;
  const auto dir = testing::make_fixture("load_sim", o);
  fs::remove(dir / "curves.csv");
  fs::remove(dir / "provenance.json");
  fs::remove(dir / "config.toml");
  const auto d = load_run(dir);
  EXPECT_FALSE(d.results.before.has_value());
  EXPECT_TRUE(d.curves.empty());
  EXPECT_TRUE(d.cameras.empty());
  EXPECT_TRUE(d.provenance.is_null());
  EXPECT_TRUE(d.config_toml.empty());
}

TEST(RunData, MalformedResultsNameTheFileAndKey) {
  const std::string row =
      R"({"phase":"simulation","observer":"shooter","target":"ball","l":2,"n":4,"log_det_R":0.2,"aic":1})";
  EXPECT_EQ(error_of("{\"table1\": [" + row +
                     ", "
                     "{\"phase\":\"simulation\",\"observer\":\"s\",\"target\":\"b\",\"l\":1,\"n\":"
                     "\"four\"}]}"),
            "run/results.json: key 'table1[1].n': expected an integer, got string");
  EXPECT_EQ(error_of("{\"seed\": 1}"), "run/results.json: key 'table1': missing");
  EXPECT_EQ(error_of("{\"table1\": [], \"table2\": {\"before\": {\"trials\": 1}}}"),
            "run/results.json: key 'table2.before.shoot_success': missing");
  const std::string m =
      R"({"trials": 1, "shoot_success": 0, "pass_success": 0, "collisions": 0, "avg_steps": 1})";
  EXPECT_EQ(error_of("{\"table1\": [], \"table2\": {\"before\": " + m + ", \"after\": " + m +
                     ", \"transfer\": 3}}"),
            "run/results.json: key 'table2.transfer': expected a string, got number");
  const std::string e = R"("endings": {"goal": 0, "ball_out": 0, "ball_escaped": 0, "no_pass": 1, )"
                        R"("untouched_after_pass": 0, "touched_no_goal": 0})";
  const std::string m2 =
      R"({"trials": 2, "shoot_success": 0, "pass_success": 0, "collisions": 0, "avg_steps": 1, )";
  EXPECT_EQ(error_of("{\"table1\": [], \"evaluation\": {\"sim\": " + m2 + e + "}}}"),
            "run/results.json: key 'evaluation.sim.endings': the endings sum to 1, not to the 2 "
            "trials");
  EXPECT_EQ(
      error_of("{\"table1\": [], \"evaluation\": {\"sim\": " + m2 + R"("endings": {"goal": 2}}}})"),
      "run/results.json: key 'evaluation.sim.endings.ball_out': missing");
  // Counts of trials beyond the batch, and negative steps (since session 25).
  EXPECT_EQ(error_of(R"({"table1": [], "evaluation": {"sim": {"trials": 2, "shoot_success": 3, )"
                     R"("pass_success": 0, "collisions": 0, "avg_steps": 1}}})"),
            "run/results.json: key 'evaluation.sim.shoot_success': 3 trials of 2");
  EXPECT_EQ(error_of(R"({"table1": [], "evaluation": {"sim": {"trials": 2, "shoot_success": 0, )"
                     R"("pass_success": 0, "collisions": 5, "avg_steps": 1}}})"),
            "run/results.json: key 'evaluation.sim.collisions': 5 trials of 2");
  EXPECT_EQ(error_of(R"({"table1": [], "evaluation": {"sim": {"trials": 2, "shoot_success": 0, )"
                     R"("pass_success": 0, "collisions": 0, "avg_steps": -1}}})"),
            "run/results.json: key 'evaluation.sim.avg_steps': expected a number >= 0");
  EXPECT_EQ(
      error_of("{\"table1\": [], \"evaluation\": {\"sim\": " + m2 + R"("shooter_still": 3}}})"),
      "run/results.json: key 'evaluation.sim.shooter_still': 3 trials of 2");
  EXPECT_EQ(error_of("{\"table1\": [], \"evaluation\": {\"sim\": " + m2 +
                     R"("shooter_wall_steps": 3}}})"),
            "run/results.json: key 'evaluation.sim.shooter_wall_steps': 3 steps, more than the "
            "trials' 2");
  EXPECT_EQ(error_of("{\"table1\": [], \"evaluation\": {\"sim\": " + m2 +
                     R"("collisions_after_pass": 1}}})"),
            "run/results.json: key 'evaluation.sim.collisions_after_pass': 1 trials, more than the "
            "0 with a collision");
  EXPECT_EQ(error_of("{\"table1\": [], \"evaluation\": {\"sim\": " + m2 +
                     R"("ball_wall_steps": 1, "ball_corner_steps": 2}}})"),
            "run/results.json: key 'evaluation.sim.ball_corner_steps': 2 steps, more than the 1 "
            "at a wall");
  EXPECT_EQ(
      error_of("{\"table1\": [], \"evaluation\": {\"sim\": " + m2 + R"("ball_wall_steps": 1}}})"),
      "run/results.json: key 'evaluation.sim.ball_corner_steps': missing");
  EXPECT_EQ(error_of("{\"table1\": [], \"evaluation\": {\"sim\": {\"trials\": -3}}}"),
            "run/results.json: key 'evaluation.sim.trials': expected a count >= 0");
  EXPECT_NE(error_of("{\"table1\": [").find("run/results.json: not valid JSON"), std::string::npos);
  EXPECT_EQ(error_of("[1]"), "run/results.json: key '(top level)': expected an object");
}

TEST(RunData, MissingOrBrokenFilesAreInputErrors) {
  const auto dir = testing::make_fixture("broken");
  std::ofstream(dir / "replays" / "sim_eval_0.json")
      << R"({"world":"sim","robots":[{"name":"a"}],"steps":[{"t":0,"robots":[[0,0]],"ball":[0,0]}]})";
  try {
    load_run(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "sim_eval_0.json: key 'steps[0].robots[0]': expected [x, y, theta]"),
              std::string::npos)
        << e.what();
  }
  fs::remove(dir / "results.json");
  EXPECT_THROW(load_run(dir), InputError);
  EXPECT_THROW(load_run(dir / "nope"), InputError);
}

TEST(RunData, CurvesCsvErrorsNameTheLine) {
  try {
    parse_curves_csv(
        "phase,metric,window_index,trial_end,value\ncva:passer,pass_success,0,50,0.1\ncva:passer,"
        "pass_success,1,100,x\n",
        "curves.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "curves.csv:3: value: not a number: 'x'");
  }
  EXPECT_THROW(parse_curves_csv("a,b\n", "curves.csv"), InputError);
}

}  // namespace
}  // namespace cvarl::report
