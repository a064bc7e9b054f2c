#include "cvarl/report/run_data.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cvarl/core/error.h"
#include "cvarl/experiment/results.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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
  EXPECT_EQ(d.results.before->clean_pass, 12);
  EXPECT_EQ(d.results.after->clean_pass, 9);
  EXPECT_EQ(d.results.comparison.front().second.endings.size(), kEndingKeys.size());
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

// results.json with `patch` applied to the smallest file that loads.
template <class Patch>
std::string error_with(Patch patch) {
  json r = testing::minimal_results_json();
  patch(r);
  return error_of(r.dump());
}

TEST(RunData, TheMinimalResultsLoad) {
  EXPECT_EQ(error_of(testing::minimal_results_json().dump()), "");
}

TEST(RunData, ResultsOfAnotherSchemaVersionAreRefused) {
  EXPECT_EQ(error_with([](json& r) { r.erase("format"); }),
            "run/results.json: key 'format': missing");
  EXPECT_EQ(error_with([](json& r) { r["format"] = "cvarl.other"; }),
            "run/results.json: key 'format': expected \"cvarl.results\", got \"cvarl.other\"");
  EXPECT_EQ(error_with([](json& r) {
              r.erase("schema_version");
              r["version"] = 1;
            }),
            "run/results.json: key 'schema_version': missing (the file has 'version' 1, an older "
            "schema); this cvarl reads schema version 3");
  EXPECT_EQ(error_with([](json& r) { r.erase("schema_version"); }),
            "run/results.json: key 'schema_version': missing");
  EXPECT_EQ(error_with([](json& r) { r["schema_version"] = 2; }),
            "run/results.json: key 'schema_version': unsupported schema version 2 (this cvarl "
            "reads 3)");
  EXPECT_EQ(error_with([](json& r) { r["schema_version"] = "2"; }),
            "run/results.json: key 'schema_version': expected an integer, got string");
}

// Every key the writer writes is required.
TEST(RunData, EveryKeyOfABatchIsRequired) {
  for (const char* key : {"trials", "shoot_success", "pass_success", "clean_pass", "collisions",
                          "avg_steps", "endings", "shooter_still", "shooter_wall_steps",
                          "collisions_after_pass", "ball_wall_steps", "ball_corner_steps"}) {
    EXPECT_EQ(error_with([&](json& r) { r["comparison"]["cva"].erase(key); }),
              fmt::format("run/results.json: key 'comparison.cva.{}': missing", key));
  }
  for (const char* key : {"seed", "table1", "evaluation", "comparison"}) {
    EXPECT_EQ(error_with([&](json& r) { r.erase(key); }),
              fmt::format("run/results.json: key '{}': missing", key));
  }
  EXPECT_EQ(error_with([](json& r) { r["evaluation"].erase("sim"); }),
            "run/results.json: key 'evaluation.sim': missing");
  EXPECT_EQ(error_with([](json& r) {
              r["comparison"] = {{"raw", r["comparison"]["cva"]}};
            }),
            "run/results.json: key 'comparison.cva': missing");
  EXPECT_EQ(error_with([](json& r) {
              r["table1"] = json::array({{{"phase", "simulation"},
                                          {"observer", "shooter"},
                                          {"target", "ball"},
                                          {"l", 2},
                                          {"n", 4},
                                          {"log_det_R", 0.2},
                                          {"aic", 1},
                                          {"lag_at_cap", false},
                                          {"order_at_cap", false}}});
            }),
            "run/results.json: key 'table1[0].candidates': missing");
  const json batch = testing::batch_json(2, 1, 1, 0, 0, 10);
  EXPECT_EQ(error_with([&](json& r) {
              r["table2"] = {{"before", batch}, {"after", batch}};
            }),
            "run/results.json: key 'table2.transfer': missing");
  EXPECT_EQ(error_with([&](json& r) {
              r["table2"] = {{"before", batch}, {"after", batch}, {"transfer", 3}};
            }),
            "run/results.json: key 'table2.transfer': expected a string, got number");
  EXPECT_EQ(error_with([&](json& r) {
              r["table2"] = {{"before", {{"trials", 1}}}};
            }),
            "run/results.json: key 'table2.before.shoot_success': missing");
}

TEST(RunData, MalformedResultsNameTheFileAndKey) {
  EXPECT_EQ(error_with([](json& r) {
              r["table1"] = json::array({{{"phase", "simulation"},
                                          {"observer", "s"},
                                          {"target", "b"},
                                          {"l", 1},
                                          {"n", "four"}}});
            }),
            "run/results.json: key 'table1[0].n': expected an integer, got string");
  // One batch of 2 trials of 1 step each, changed by `patch`.
  auto batch_error = [](auto patch) {
    return error_with([&](json& r) {
      json& b = r["evaluation"]["sim"];
      b = testing::batch_json(2, 0, 1, 0, 0, 1);
      patch(b);
    });
  };
  EXPECT_EQ(batch_error([](json& b) { b["endings"]["no_pass"] = 1; }),
            "run/results.json: key 'evaluation.sim.endings': the endings sum to 1, not to the 2 "
            "trials");
  EXPECT_EQ(batch_error([](json& b) { b["endings"].erase("ball_out"); }),
            "run/results.json: key 'evaluation.sim.endings.ball_out': missing");
  // Counts beyond what holds them, and negative steps.
  EXPECT_EQ(batch_error([](json& b) { b["shoot_success"] = 3; }),
            "run/results.json: key 'evaluation.sim.shoot_success': 3 trials of 2");
  EXPECT_EQ(batch_error([](json& b) { b["collisions"] = 5; }),
            "run/results.json: key 'evaluation.sim.collisions': 5 trials of 2");
  EXPECT_EQ(batch_error([](json& b) { b["clean_pass"] = 2; }),
            "run/results.json: key 'evaluation.sim.clean_pass': 2 trials of 1 with a pass");
  EXPECT_EQ(batch_error([](json& b) { b["avg_steps"] = -1; }),
            "run/results.json: key 'evaluation.sim.avg_steps': expected a number >= 0");
  EXPECT_EQ(batch_error([](json& b) { b["shooter_still"] = 3; }),
            "run/results.json: key 'evaluation.sim.shooter_still': 3 trials of 2");
  EXPECT_EQ(batch_error([](json& b) { b["shooter_wall_steps"] = 3; }),
            "run/results.json: key 'evaluation.sim.shooter_wall_steps': 3 steps, more than the "
            "trials' 2");
  EXPECT_EQ(batch_error([](json& b) { b["collisions_after_pass"] = 1; }),
            "run/results.json: key 'evaluation.sim.collisions_after_pass': 1 trials of 0 with a "
            "collision");
  EXPECT_EQ(batch_error([](json& b) {
              b["ball_wall_steps"] = 1;
              b["ball_corner_steps"] = 2;
            }),
            "run/results.json: key 'evaluation.sim.ball_corner_steps': 2 steps, more than the 1 "
            "at a wall");
  EXPECT_EQ(batch_error([](json& b) { b["trials"] = -3; }),
            "run/results.json: key 'evaluation.sim.trials': expected a count >= 0");
  EXPECT_NE(error_of("{\"table1\": [").find("run/results.json: not valid JSON"), std::string::npos);
  EXPECT_EQ(error_of("[1]"), "run/results.json: key '(top level)': expected an object");
}

// The writer's batches (experiment::to_json of an Evaluation) read back
// with every count, clean_pass included.
TEST(RunData, TheWritersBatchesRoundTrip) {
  experiment::Evaluation e;
  e.trials = 20;
  e.shoot_success = 7;
  e.pass_success = 15;
  e.clean_pass = 4;
  e.collisions = 3;
  e.avg_steps = 312.5;
  e.endings = {7, 2, 0, 5, 3, 3};
  e.shooter_still = 2;
  e.shooter_wall_steps = 400;
  e.collisions_after_pass = 1;
  e.ball_wall_steps = 900;
  e.ball_corner_steps = 80;
  json r = testing::minimal_results_json();
  r["evaluation"]["sim"] = experiment::to_json(e);
  r["schema_version"] = experiment::kResultsSchemaVersion;
  const Results back = parse_results(r.dump(), "results.json");
  const Metrics& m = back.evaluation.at("sim");
  EXPECT_EQ(m.trials, 20);
  EXPECT_EQ(m.shoot_success, 7);
  EXPECT_EQ(m.pass_success, 15);
  EXPECT_EQ(m.clean_pass, 4);
  EXPECT_EQ(m.collisions, 3);
  EXPECT_EQ(m.avg_steps, 312.5);
  EXPECT_EQ(m.endings, (std::vector<int>{7, 2, 0, 5, 3, 3}));
  EXPECT_EQ(m.shooter_still, 2);
  EXPECT_EQ(m.shooter_wall_steps, 400);
  EXPECT_EQ(m.collisions_after_pass, 1);
  EXPECT_EQ(m.ball_wall_steps, 900);
  EXPECT_EQ(m.ball_corner_steps, 80);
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
