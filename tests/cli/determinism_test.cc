// The same seed gives byte-identical outputs across
// repeated runs and across thread counts. `cvarl run --world sim` on a config
// cut to a few trials, with every baseline, run again and again with
// --threads 1, 2 and 5 (one method per thread): results.json, curves.csv,
// every model, agent and replay are the same bytes. Also when a run on two
// threads is killed after a checkpoint and resumed on one or two.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_run.h"
#include "cli/tiny_config.h"

namespace {

namespace fs = std::filesystem;
using cvarl::testing::slurp;

// Every output but the log and the provenance (wall times) and the checkpoint.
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

// The files in which `a` and `b` differ, for the failure message.
std::string differences(const std::map<std::string, std::string>& a,
                        const std::map<std::string, std::string>& b) {
  std::string s;
  for (const auto& [name, bytes] : a) {
    auto it = b.find(name);
    if (it == b.end()) {
      s += " " + name + " (missing)";
    } else if (it->second != bytes) {
      s += " " + name;
    }
  }
  for (const auto& [name, bytes] : b) {
    if (!a.count(name)) s += " " + name + " (extra)";
  }
  return s.empty() ? "none" : s;
}

toml::table tiny_config() { return cvarl::testing::tiny_run_config({"raw", "window", "true_state", "random"}); }

class Determinism : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cvarl_determinism_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ostringstream ss;
    ss << tiny_config() << "\n";
    config_ = dir_ / "tiny.toml";
    std::ofstream(config_) << ss.str();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `cvarl -q <args>`, with CVARL_TEST_KILL_AT=kill_at when positive.
  // Returns the exit code, or -signal when a signal ended it.
  int run(const std::string& args, int kill_at = 0) {
    std::string cmd;
    if (kill_at > 0) cmd = "CVARL_TEST_KILL_AT=" + std::to_string(kill_at) + " ";
    cmd += std::string(CVARL_BINARY) + " -q " + args + " 2> " + (dir_ / "stderr").string();
    // sh -c reports a child killed by a signal as exit status 128 + signal.
    const int status = std::system(cmd.c_str());
    if (!WIFEXITED(status)) return -1;
    const int code = WEXITSTATUS(status);
    return code > 128 ? -(code - 128) : code;
  }
  std::string fresh(const fs::path& out, int threads, int seed = 5) const {
    return "run --world sim --no-report --checkpoint-every 4 --config " + config_.string() +
           " --seed " + std::to_string(seed) + " --threads " + std::to_string(threads) + " --out " +
           out.string();
  }
  std::string err() const { return slurp(dir_ / "stderr"); }

  fs::path dir_, config_;
};

TEST_F(Determinism, RepeatedRunsAndEveryThreadCountGiveTheSameBytes) {
  ASSERT_EQ(run(fresh(dir_ / "t1", 1)), 0) << err();
  const auto expected = outputs(dir_ / "t1");
  ASSERT_TRUE(expected.count("results.json"));
  const auto results = nlohmann::json::parse(expected.at("results.json"));
  for (const char* m : {"cva", "raw", "window", "true_state", "random"}) {
    EXPECT_TRUE(results.at("comparison").contains(m)) << m;
  }
  EXPECT_TRUE(expected.count("agents/window_shooter.json"));
  EXPECT_TRUE(expected.count("curves.csv"));
  EXPECT_TRUE(expected.count("replays/sim_eval_0.json"));
  for (const auto& [name, threads] : std::vector<std::pair<std::string, int>>{
           {"t1_again", 1}, {"t2", 2}, {"t2_again", 2}, {"t5", 5}}) {
    ASSERT_EQ(run(fresh(dir_ / name, threads)), 0) << err();
    const auto got = outputs(dir_ / name);
    EXPECT_TRUE(got == expected) << name << ": differs in" << differences(expected, got);
  }
  // Without checkpoints, too.
  ASSERT_EQ(run(fresh(dir_ / "t2_nock", 2) + " --no-checkpoint"), 0) << err();
  EXPECT_TRUE(outputs(dir_ / "t2_nock") == expected);
  // The outputs depend on the seed at all.
  ASSERT_EQ(run(fresh(dir_ / "seed6", 2, 6)), 0) << err();
  EXPECT_NE(slurp(dir_ / "seed6" / "results.json"), expected.at("results.json"));
}

TEST_F(Determinism, ARunOnTwoThreadsKilledAfterACheckpointResumesToTheSameBytes) {
  ASSERT_EQ(run(fresh(dir_ / "ref", 1)), 0) << err();
  const auto expected = outputs(dir_ / "ref");
  const int total = nlohmann::json::parse(slurp(dir_ / "ref" / "checkpoint" / "state.json"))
                        .at("checkpoints")
                        .get<int>();
  ASSERT_GT(total, 20);
  // Early (the estimating phase), while the methods run side by side, near the end.
  for (int k : {2, total / 2, total - 3}) {
    for (int resume_threads : {1, 2}) {
      const fs::path out =
          dir_ / ("kill" + std::to_string(k) + "_" + std::to_string(resume_threads));
      EXPECT_EQ(run(fresh(out, 2), k), -SIGKILL) << "k = " << k << ": " << err();
      EXPECT_FALSE(fs::exists(out / "results.json"));
      ASSERT_EQ(
          run("run --resume " + out.string() + " --no-report --checkpoint-every 4 --threads " +
              std::to_string(resume_threads)),
          0)
          << err();
      const auto got = outputs(out);
      EXPECT_TRUE(got == expected)
          << "killed after checkpoint " << k << " of " << total << ", resumed on " << resume_threads
          << " threads: differs in" << differences(expected, got);
    }
  }
}

TEST_F(Determinism, ThreadsOutOfRangeExitTwoWithOneLine) {
  for (const char* bad : {"0", "-1", "65", "two", "1e9"}) {
    const fs::path out = dir_ / "bad";
    const int rc = run("run --world sim --config " + config_.string() + " --threads " + bad +
                       " --out " + out.string());
    EXPECT_EQ(rc, 2) << bad;
    const std::string e = err();
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    EXPECT_NE(e.find("--threads"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(out / "results.json"));
  }
}

}  // namespace
