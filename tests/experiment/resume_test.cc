// Resume (experiment/checkpoint.h, `cvarl run --resume`): a run stopped
// right after any of its checkpoints -- mid-phase in each simulation phase,
// between phases, and twice in a row -- finishes with the same results.json
// bytes (and the same agents, models, curves and replays) as an
// uninterrupted run. Resuming refuses a directory without a checkpoint or
// with another config, and a finished run is left alone.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/experiment/checkpoint.h"
#include "cvarl/experiment/run.h"
#include "cvarl/experiment/sim_env.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every output of a run that must not depend on interruptions: all files
// but the log, the provenance (wall times) and the checkpoint itself.
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel == "run.log" || rel == "provenance.json" || rel.rfind("checkpoint", 0) == 0) continue;
    out[rel] = slurp(e.path());
  }
  return out;
}

json manifest(const fs::path& run) { return json::parse(slurp(run / "checkpoint" / "state.json")); }

class Resume : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = tmp_.write("tiny.toml", testing::tiny_table_with_learning_baseline());
  }

  RunOptions options(const fs::path& out) const {
    RunOptions o;
    o.config = config_;
    o.out = out;
    o.seed = 11;
    o.world = "sim";
    o.checkpoint.every_sim = 3;
    return o;
  }
  RunOptions resume_options(const fs::path& out) const {
    RunOptions o = options(out);
    o.resume = true;
    o.config = fs::path();
    return o;
  }

  // A run stopped after checkpoint `stop_after` (inside `step`) and resumed
  // ends with the bytes `expected`.
  template <class Outputs>
  void expect_stop_and_resume_to(const std::string& step, int stop_after,
                                 const Outputs& expected) const {
    const fs::path dir = tmp_.path() / step;
    RunOptions o = options(dir);
    o.checkpoint.stop_after = stop_after;
    EXPECT_THROW(run_experiment(o), CheckpointStop) << step;
    ASSERT_EQ(run_experiment(resume_options(dir)), 0) << step;
    EXPECT_TRUE(outputs(dir) == expected) << "resumed mid-way through " << step;
  }

  // Step in progress -> the first checkpoint showing it mid-phase, from runs
  // stopped after checkpoint 1, 2, ... until `last` shows up (or the run ends).
  std::map<std::string, int> partial_checkpoints_until(const std::string& last) const {
    std::map<std::string, int> partial_at;
    for (int k = 1;; ++k) {
      const fs::path probe = tmp_.path() / ("probe" + std::to_string(k));
      RunOptions o = options(probe);
      o.checkpoint.stop_after = k;
      try {
        run_experiment(o);
        break;
      } catch (const CheckpointStop&) {
      }
      const json m = manifest(probe);
      if (!m.at("partial").is_null())
        partial_at.emplace(m["partial"]["step"].get<std::string>(), k);
      fs::remove_all(probe);
      if (partial_at.count(last)) break;
    }
    return partial_at;
  }

  testing::QuietProgress quiet_;
  testing::TempDir tmp_;
  fs::path config_;
};

// ---- resuming a run ------------------------------------------------------------

TEST_F(Resume, CheckpointingLeavesResultsUnchangedAndCompletes) {
  const fs::path plain = tmp_.path() / "plain", ckpt = tmp_.path() / "ckpt";
  RunOptions a = options(plain);
  a.checkpoints = false;
  ASSERT_EQ(run_experiment(a), 0);
  ASSERT_EQ(run_experiment(options(ckpt)), 0);
  EXPECT_EQ(outputs(plain), outputs(ckpt));
  EXPECT_FALSE(fs::exists(plain / "checkpoint"));
  const json m = manifest(ckpt);
  EXPECT_TRUE(m.at("complete").get<bool>());
  EXPECT_GT(m.at("checkpoints").get<int>(), 20);
  // Complete: only the manifest is left.
  EXPECT_FALSE(fs::exists(ckpt / "checkpoint" / "steps"));
  EXPECT_FALSE(fs::exists(ckpt / "checkpoint" / "records"));
  EXPECT_TRUE(run_is_complete(ckpt));
  EXPECT_FALSE(run_is_complete(plain));
}

TEST_F(Resume, ResumedFromEveryCheckpointFinishesWithTheSameBytes) {
  const fs::path ref = tmp_.path() / "ref";
  ASSERT_EQ(run_experiment(options(ref)), 0);
  const auto expected = outputs(ref);
  ASSERT_TRUE(expected.count("results.json"));
  ASSERT_TRUE(expected.count("agents/cva_passer.json"));
  ASSERT_TRUE(expected.count("agents/raw_shooter.json"));
  const int total = manifest(ref).at("checkpoints").get<int>();

  // A chain of runs, each resumed from the checkpoint the one before it
  // stopped at and stopped right after its own first: the run is resumed
  // from every one of its checkpoints, and still ends with the same bytes.
  const fs::path chain = tmp_.path() / "chain";
  RunOptions first = options(chain);
  first.checkpoint.stop_after = 1;
  EXPECT_THROW(run_experiment(first), CheckpointStop);
  std::map<std::string, int> partial_at;  // step in progress -> the first checkpoint showing it
  std::set<std::string> finished_last;
  int k = 1;
  for (;; ++k) {
    ASSERT_LE(k, total) << "more checkpoints than the uninterrupted run's";
    const json m = manifest(chain);
    EXPECT_FALSE(m.at("complete").get<bool>());
    EXPECT_EQ(m.at("checkpoints").get<int>(), k);
    EXPECT_FALSE(fs::exists(chain / "results.json"));
    if (!m.at("partial").is_null()) {
      partial_at.emplace(m["partial"]["step"].get<std::string>(), k);
    } else if (!m.at("finished").empty()) {
      finished_last.insert(m["finished"].back().get<std::string>());
    }
    RunOptions next = resume_options(chain);
    next.checkpoint.stop_after = 1;
    try {
      ASSERT_EQ(run_experiment(next), 0);
      break;  // nothing was left after checkpoint k but the results
    } catch (const CheckpointStop&) {
    }
  }
  EXPECT_EQ(k, total);
  EXPECT_TRUE(outputs(chain) == expected);
  EXPECT_TRUE(run_is_complete(chain));
  // Mid-phase in every simulation phase, the baselines' included, and
  // between phases (identification has no trials).
  for (const char* step : {"sim.estimate", "cva.passer.modules", "cva.passer.coordination",
                           "cva.shooter.modules", "cva.shooter.coordination", "cva.evaluation",
                           "raw.passer.modules", "raw.passer.coordination", "raw.shooter.modules",
                           "raw.shooter.coordination", "raw.evaluation", "random.evaluation"}) {
    EXPECT_TRUE(partial_at.count(step)) << step << " was never checkpointed mid-phase";
  }
  EXPECT_TRUE(finished_last.count("sim.identify"));
  EXPECT_TRUE(finished_last.count("cva.evaluation"));

  // And single interruptions, mid-way through some phases, resumed to the end.
  for (const char* step : {"sim.estimate", "cva.passer.coordination", "cva.shooter.modules",
                           "cva.evaluation", "raw.shooter.coordination", "random.evaluation"}) {
    if (!partial_at.count(step)) continue;
    const fs::path dir = tmp_.path() / step;
    RunOptions o = options(dir);
    o.checkpoint.stop_after = partial_at[step];
    EXPECT_THROW(run_experiment(o), CheckpointStop) << step;
    EXPECT_EQ(manifest(dir).at("partial").at("step"), step);
    ASSERT_EQ(run_experiment(resume_options(dir)), 0) << step;
    EXPECT_TRUE(outputs(dir) == expected) << "resumed mid-way through " << step;
  }
}

TEST_F(Resume, StoppedTwiceFinishesWithTheSameBytes) {
  const fs::path ref = tmp_.path() / "ref", dir = tmp_.path() / "twice";
  ASSERT_EQ(run_experiment(options(ref)), 0);
  RunOptions first = options(dir);
  first.checkpoint.stop_after = 9;
  EXPECT_THROW(run_experiment(first), CheckpointStop);
  RunOptions second = resume_options(dir);
  second.checkpoint.stop_after = 7;
  second.checkpoint.every_sim = 3;  // intervals may change between processes
  EXPECT_THROW(run_experiment(second), CheckpointStop);
  EXPECT_EQ(manifest(dir).at("checkpoints").get<int>(), 16);
  ASSERT_EQ(run_experiment(resume_options(dir)), 0);
  EXPECT_TRUE(outputs(dir) == outputs(ref));
  // run.log tells the story: the phases of all three processes and the resumes.
  const std::string log = slurp(dir / "run.log");
  EXPECT_NE(log.find("estimating phase"), std::string::npos) << log;
  EXPECT_NE(log.find("resumed from the checkpoint"), std::string::npos) << log;
  EXPECT_NE(log.find("random: evaluation"), std::string::npos) << log;
}

TEST_F(Resume, RefusesWithoutCheckpointOrWithAnotherConfig) {
  // No checkpoint at all.
  const fs::path none = tmp_.path() / "none";
  fs::create_directories(none);
  try {
    run_experiment(resume_options(none));
    ADD_FAILURE() << "resumed a directory without a checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no checkpoint"), std::string::npos) << e.what();
  }
  // A run stopped early, whose config.toml was then edited.
  const fs::path dir = tmp_.path() / "edited";
  RunOptions o = options(dir);
  o.checkpoint.stop_after = 5;
  EXPECT_THROW(run_experiment(o), CheckpointStop);
  const std::string original = slurp(dir / "config.toml");
  std::ofstream(dir / "config.toml", std::ios::app) << "# edited\n";
  try {
    run_experiment(resume_options(dir));
    ADD_FAILURE() << "resumed with an edited config";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("config.toml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("differs"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "config.toml", std::ios::trunc) << original;
  // Options that disagree with the run's.
  RunOptions seed = resume_options(dir);
  seed.seed = 12;
  seed.seed_given = true;
  EXPECT_THROW(run_experiment(seed), InputError);
  RunOptions world = resume_options(dir);
  world.world = "both";
  world.world_given = true;
  EXPECT_THROW(run_experiment(world), InputError);
  RunOptions other = resume_options(dir);
  toml::table t = testing::tiny_table_with_learning_baseline();
  t["sysid"].as_table()->insert_or_assign("estimate_trials", 9);
  other.config = tmp_.write("other.toml", t);
  other.config_given = true;
  EXPECT_THROW(run_experiment(other), InputError);
  // The same options as the run's are fine, and it finishes.
  RunOptions same = resume_options(dir);
  same.config = config_;
  same.config_given = same.seed_given = same.world_given = true;
  EXPECT_FALSE(fs::exists(dir / "results.json"));
  EXPECT_EQ(run_experiment(same), 0);
  EXPECT_TRUE(fs::exists(dir / "results.json"));
}

TEST_F(Resume, DamagedManifestIsAnInputErrorNamingIt) {
  const fs::path dir = tmp_.path() / "damaged";
  RunOptions o = options(dir);
  o.checkpoint.stop_after = 6;
  EXPECT_THROW(run_experiment(o), CheckpointStop);
  const fs::path state = dir / "checkpoint" / "state.json";
  const std::string text = slurp(state);
  std::ofstream(state, std::ios::trunc) << text.substr(0, text.size() / 2);
  try {
    run_experiment(resume_options(dir));
    ADD_FAILURE() << "resumed from a truncated manifest";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("state.json"), std::string::npos) << e.what();
  }
}

// A manifest or a finished step's file of another version is refused with
// the file, the version found and the one expected.
TEST_F(Resume, CheckpointRecordsOfAnotherVersionAreRefused) {
  const fs::path dir = tmp_.path() / "versions";
  RunOptions o = options(dir);
  o.checkpoint.stop_after = 6;
  EXPECT_THROW(run_experiment(o), CheckpointStop);
  auto resume_error = [&] {
    try {
      run_experiment(resume_options(dir));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("resumed");
  };
  auto set_version = [](const fs::path& file, int version) {
    json j = json::parse(slurp(file));
    j["version"] = version;
    std::ofstream(file, std::ios::trunc) << j.dump();
  };
  const fs::path state = dir / "checkpoint" / "state.json";
  const std::string manifest = slurp(state);
  EXPECT_EQ(json::parse(manifest)["version"], kManifestVersion);
  set_version(state, kManifestVersion - 1);
  EXPECT_EQ(resume_error(), fmt::format("{}: key 'version': unsupported version {} (expected {})",
                                        state.string(), kManifestVersion - 1, kManifestVersion));
  std::ofstream(state, std::ios::trunc) << manifest;
  const fs::path step = dir / "checkpoint" / "steps" / "sim.estimate.json";
  ASSERT_TRUE(fs::exists(step));
  EXPECT_EQ(json::parse(slurp(step))["version"], kStepVersion);
  set_version(step, kStepVersion + 1);
  EXPECT_EQ(resume_error(), fmt::format("{}: key 'version': unsupported version {} (expected {})",
                                        step.string(), kStepVersion + 1, kStepVersion));
}

TEST_F(Resume, AFinishedRunIsLeftAlone) {
  const fs::path dir = tmp_.path() / "done";
  ASSERT_EQ(run_experiment(options(dir)), 0);
  const auto before = outputs(dir);
  const std::string log = slurp(dir / "run.log");
  const auto stamp = fs::last_write_time(dir / "results.json");
  EXPECT_EQ(run_experiment(resume_options(dir)), 0);
  EXPECT_EQ(fs::last_write_time(dir / "results.json"), stamp);
  EXPECT_EQ(slurp(dir / "run.log"), log);
  EXPECT_TRUE(outputs(dir) == before);
}

}  // namespace
}  // namespace cvarl::experiment

namespace cvarl::experiment {
namespace {

// Q(lambda) (Watkins' form) and relative margins keep their state in the agent files: a run
// with both, stopped in the shooter's module pass and again in its
// coordination and resumed, ends with the uninterrupted run's bytes; and
// they change what is learned (not the lambda = 0, absolute-margin result).
TEST_F(Resume, TracesAndRelativeMarginsResumeToTheSameBytes) {
  toml::table root = testing::tiny_table_with_learning_baseline();
  toml::table learn = *root["learn"].as_table();
  learn.insert_or_assign("lambda", 0.0);
  learn.insert_or_assign("relearn_lambda", 0.0);
  learn.insert_or_assign("margin", 0.05);
  learn.insert_or_assign("margin_relative", false);
  testing::set_table(root, "learn", learn);
  config_ = tmp_.write("plain.toml", root);
  const fs::path plain = tmp_.path() / "plain";
  ASSERT_EQ(run_experiment(options(plain)), 0);
  EXPECT_EQ(json::parse(outputs(plain).at("agents/cva_shooter.json")).count("lambda"), 0u);
  EXPECT_EQ(json::parse(outputs(plain).at("agents/cva_shooter.json")).count("relearn_lambda"), 0u);
  learn.insert_or_assign("lambda", 0.7);
  learn.insert_or_assign("margin", 0.5);
  learn.insert_or_assign("margin_relative", true);
  learn.insert_or_assign("relearn_lambda", 0.8);
  testing::set_table(root, "learn", learn);
  config_ = tmp_.write("traces.toml", root);

  const fs::path ref = tmp_.path() / "ref";
  ASSERT_EQ(run_experiment(options(ref)), 0);
  const auto expected = outputs(ref);
  EXPECT_NE(expected.at("results.json"), outputs(plain).at("results.json"));
  const json shooter = json::parse(expected.at("agents/cva_shooter.json"));
  EXPECT_EQ(shooter.at("lambda").get<double>(), 0.7);
  EXPECT_EQ(json::parse(expected.at("agents/raw_shooter.json")).at("lambda").get<double>(), 0.7);
  EXPECT_TRUE(shooter.at("margin_relative").get<bool>());
  EXPECT_EQ(shooter.at("relearn_lambda").get<double>(), 0.8);
  EXPECT_TRUE(shooter.at("coordinated").get<bool>());
  // Coordination fixed one margin per module: 0.5 x its mean spread.
  const json margins = shooter.at("options").at("module_margins");
  ASSERT_EQ(margins.size(), 2u);
  EXPECT_GE(margins[0].get<double>(), 0.0);

  // find the checkpoints inside the shooter's two stages
  std::map<std::string, int> partial_at = partial_checkpoints_until("cva.shooter.coordination");
  ASSERT_TRUE(partial_at.count("cva.shooter.modules"));
  ASSERT_TRUE(partial_at.count("cva.shooter.coordination"));
  const fs::path dir = tmp_.path() / "resumed";
  RunOptions first = options(dir);
  first.checkpoint.stop_after = partial_at["cva.shooter.modules"];
  EXPECT_THROW(run_experiment(first), CheckpointStop);
  RunOptions second = resume_options(dir);
  second.checkpoint.stop_after =
      partial_at["cva.shooter.coordination"] - partial_at["cva.shooter.modules"];
  EXPECT_THROW(run_experiment(second), CheckpointStop);
  EXPECT_EQ(manifest(dir).at("partial").at("step"), "cva.shooter.coordination");
  ASSERT_EQ(run_experiment(resume_options(dir)), 0);
  EXPECT_TRUE(outputs(dir) == expected);
}

// [schedule] restarts = 2: stopped inside the second learner's module pass
// and in its validation, resumed, the run ends with the uninterrupted bytes.
TEST_F(Resume, RestartsResumeToTheSameBytes) {
  toml::table root = testing::tiny_table_with_learning_baseline();
  root["schedule"].as_table()->insert_or_assign("restarts", 2);
  root["schedule"].as_table()->insert_or_assign("restart_trials", 4);
  config_ = tmp_.write("restarts.toml", root);
  const fs::path ref = tmp_.path() / "ref";
  ASSERT_EQ(run_experiment(options(ref)), 0);
  const auto expected = outputs(ref);
  const json results = json::parse(expected.at("results.json"));
  ASSERT_EQ(results.at("restarts").at("cva").size(), 4u);
  ASSERT_EQ(results.at("restarts").at("raw").size(), 4u);
  std::map<std::string, int> partial_at = partial_checkpoints_until("cva.shooter.restart1.modules");
  ASSERT_TRUE(partial_at.count("cva.passer.restart1.modules"));
  ASSERT_TRUE(partial_at.count("cva.passer.restart1.validation"));
  ASSERT_TRUE(partial_at.count("cva.shooter.restart1.modules"));
  for (const char* step : {"cva.passer.restart1.modules", "cva.passer.restart1.validation",
                           "cva.shooter.restart1.modules"}) {
    expect_stop_and_resume_to(step, partial_at[step], expected);
  }
}

// The shooter's choice over both validations: stopped inside a shooter learner's
// second validation (after the passer's second turn), resumed, the run ends
// with the uninterrupted bytes: the kept learners come back from the
// checkpoint of the shooter's turn.
TEST_F(Resume, TheFinalShooterChoiceResumesToTheSameBytes) {
  toml::table root = testing::tiny_table_with_learning_baseline();
  root["schedule"].as_table()->insert_or_assign("restarts", 2);
  root["schedule"].as_table()->insert_or_assign("restart_trials", 4);
  root["schedule"].as_table()->insert_or_assign("passer_again_trials", 6);
  config_ = tmp_.write("pooled.toml", root);
  const fs::path ref = tmp_.path() / "ref";
  ASSERT_EQ(run_experiment(options(ref)), 0);
  const auto expected = outputs(ref);
  const json results = json::parse(expected.at("results.json"));
  int finals = 0;
  for (const auto& e : results.at("restarts").at("cva")) finals += e.at("robot") == "shooter_final";
  ASSERT_EQ(finals, 2);
  std::map<std::string, int> partial_at =
      partial_checkpoints_until("cva.shooter_final.restart1.validation");
  for (const char* step :
       {"cva.shooter_final.validation", "cva.shooter_final.restart1.validation"}) {
    ASSERT_TRUE(partial_at.count(step)) << step;
    expect_stop_and_resume_to(step, partial_at[step], expected);
  }
}

// [schedule] passer_again_trials: stopped
// inside the passer's second turn (both stages), resumed, the run ends with
// the uninterrupted bytes.
TEST_F(Resume, ThePassersSecondTurnResumesToTheSameBytes) {
  toml::table root = testing::tiny_table_with_learning_baseline();
  root["schedule"].as_table()->insert_or_assign("passer_again_trials", 15);
  config_ = tmp_.write("again.toml", root);
  const fs::path ref = tmp_.path() / "ref";
  ASSERT_EQ(run_experiment(options(ref)), 0);
  const auto expected = outputs(ref);
  EXPECT_TRUE(json::parse(expected.at("agents/cva_passer.json")).at("modules_learn"));
  std::map<std::string, int> partial_at =
      partial_checkpoints_until("cva.passer_again.coordination");
  for (const char* step : {"cva.passer_again.modules", "cva.passer_again.coordination"}) {
    ASSERT_TRUE(partial_at.count(step)) << step;
    expect_stop_and_resume_to(step, partial_at[step], expected);
  }
}

}  // namespace
}  // namespace cvarl::experiment
