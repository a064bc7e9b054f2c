// `cvarl run` killed with SIGKILL and finished by `cvarl run --resume DIR`,
// as a user (or the OOM killer) would do it: the program kills itself right
// after its k-th checkpoint (CVARL_TEST_KILL_AT=k, deterministic) or the
// test kills it after a delay (any moment); each resumed run's results.json,
// agents, models, curves and replays are the same bytes as an uninterrupted
// run's. Also: a finished run's --resume exits 0 without redoing work, and
// resuming without a checkpoint, with another config or with checkpoint
// records of another version exits 2 with one line.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/tiny_config.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

// Every output but the log, the provenance (wall times), the report (built
// from these) and the checkpoint.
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

toml::table tiny_config() { return cvarl::testing::tiny_run_config({"raw", "random"}); }

struct Outcome {
  int rc = -1;      // exit code, or -1 when killed by a signal
  int signal = 0;   // the signal that ended it
  std::string err;  // stderr
};

class ResumeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cvarl_resume_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ostringstream ss;
    ss << tiny_config() << "\n";
    config_ = dir_ / "tiny.toml";
    std::ofstream(config_) << ss.str();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Starts `cvarl -q <args>` with CVARL_TEST_KILL_AT=kill_at (0: unset);
  // with a delay, the test sends SIGKILL after it.
  Outcome run(const std::vector<std::string>& args, int kill_at = 0, int delay_ms = 0) {
    const fs::path err = dir_ / "stderr";
    pid_t pid = ::fork();
    if (pid == 0) {
      if (kill_at > 0) {
        ::setenv("CVARL_TEST_KILL_AT", std::to_string(kill_at).c_str(), 1);
      } else {
        ::unsetenv("CVARL_TEST_KILL_AT");
      }
      std::FILE* f = std::freopen(err.c_str(), "w", stderr);
      (void)f;
      std::vector<char*> argv;
      std::string bin = CVARL_BINARY, q = "-q";
      argv.push_back(bin.data());
      argv.push_back(q.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(bin.c_str(), argv.data());
      std::_Exit(127);
    }
    if (delay_ms > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      ::kill(pid, SIGKILL);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    Outcome o;
    if (WIFEXITED(status)) o.rc = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
    o.err = slurp(err);
    return o;
  }
  std::vector<std::string> fresh(const fs::path& out, const std::string& world = "sim") const {
    return {"run",
            "--config",
            config_.string(),
            "--seed",
            "5",
            "--world",
            world,
            "--out",
            out.string(),
            "--no-report",
            "--checkpoint-every",
            "4",
            "--checkpoint-every-real",
            "2",
            // One thread: the checkpoints come in one order, so a kill after
            // the k-th finds the same steps done every time.
            "--threads",
            "1"};
  }
  static std::vector<std::string> resume(const fs::path& out) {
    return {"run",
            "--resume",
            out.string(),
            "--no-report",
            "--checkpoint-every",
            "4",
            "--checkpoint-every-real",
            "2",
            "--threads",
            "1"};
  }
  static int checkpoints(const fs::path& out) {
    return json::parse(slurp(out / "checkpoint" / "state.json")).at("checkpoints").get<int>();
  }
  static bool complete(const fs::path& out) {
    return json::parse(slurp(out / "checkpoint" / "state.json")).at("complete").get<bool>();
  }
  // An uninterrupted run without checkpoints: the reference.
  std::map<std::string, std::string> reference(const std::string& world, int* total) {
    const fs::path ref = dir_ / ("ref_" + world);
    std::vector<std::string> args = fresh(ref, world);
    const Outcome r = run(args);
    EXPECT_EQ(r.rc, 0) << r.err;
    EXPECT_TRUE(complete(ref));
    *total = checkpoints(ref);
    return outputs(ref);
  }

  fs::path dir_, config_;
};

TEST_F(ResumeCli, KilledAfterCheckpointsResumesToTheSameBytes) {
  int total = 0;
  const auto expected = reference("sim", &total);
  ASSERT_TRUE(expected.count("results.json"));
  ASSERT_GT(total, 20);
  // Right after the first checkpoint (nothing done), one mid-way, the last
  // one (every phase done, no results written yet).
  for (int k : {1, total / 3, total / 2 + 1, total}) {
    const fs::path out = dir_ / ("kill" + std::to_string(k));
    const Outcome killed = run(fresh(out), k);
    EXPECT_EQ(killed.signal, SIGKILL) << "k = " << k << ": " << killed.err;
    EXPECT_FALSE(fs::exists(out / "results.json"));
    EXPECT_EQ(checkpoints(out), k);
    if (k == total / 3) {
      // What a kill in the middle of a write leaves (core/atomic_file.h): a
      // partial temporary beside the file, never a partial file. --resume
      // removes them (outputs() would list the first; the second is checked below).
      std::ofstream(out / "results.json.tmp.4242") << "{\"table1\": [";
      std::ofstream(out / "checkpoint" / "state.json.tmp.4242") << "{\"checkpoints\": ";
    }
    const Outcome resumed = run(resume(out));
    ASSERT_EQ(resumed.rc, 0) << resumed.err;
    EXPECT_TRUE(outputs(out) == expected) << "resumed after checkpoint " << k << " of " << total;
    EXPECT_TRUE(complete(out));
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    }
  }
}

TEST_F(ResumeCli, KilledTwiceAndAtRandomMomentsResumesToTheSameBytes) {
  int total = 0;
  const auto expected = reference("sim", &total);
  // Killed, killed again while resuming, then finished.
  const fs::path twice = dir_ / "twice";
  EXPECT_EQ(run(fresh(twice), 7).signal, SIGKILL);
  EXPECT_EQ(run(resume(twice), 9).signal, SIGKILL);
  EXPECT_EQ(checkpoints(twice), 16);
  ASSERT_EQ(run(resume(twice)).rc, 0);
  EXPECT_TRUE(outputs(twice) == expected);
  // Killed from outside at arbitrary moments (between or during writes):
  // whatever it left, --resume finishes the same run.
  for (int delay : {40, 150, 400}) {
    const fs::path out = dir_ / ("delay" + std::to_string(delay));
    const Outcome killed = run(fresh(out), 0, delay);
    if (killed.signal != SIGKILL) {
      EXPECT_EQ(killed.rc, 0) << killed.err;  // it finished before the kill
    }
    if (!fs::exists(out / "checkpoint" / "state.json"))
      continue;  // killed before its first checkpoint
    const Outcome resumed = run(resume(out));
    ASSERT_EQ(resumed.rc, 0) << "delay " << delay << ": " << resumed.err;
    EXPECT_TRUE(outputs(out) == expected) << "killed after " << delay << " ms";
  }
}

TEST_F(ResumeCli, TransferRunKilledInTheRealWorldResumesToTheSameBytes) {
  // Few rendered trials: 6 before (with max_lag 2, enough for the real
  // identification), 2 + 2 re-learning, 2 after.
  toml::table t = tiny_config();
  t.insert_or_assign(
      "evaluation",
      toml::table{{"sim_trials", 10}, {"real_before_trials", 6}, {"real_after_trials", 2}});
  t["schedule"].as_table()->insert_or_assign("relearn_trials", 2);
  t["sysid"].as_table()->insert_or_assign("max_lag", 2);
  {
    std::ostringstream ss;
    ss << t << "\n";
    std::ofstream(config_, std::ios::trunc) << ss.str();
  }
  int sim_total = 0, total = 0;
  const auto expected = reference("both", &total);
  reference("sim", &sim_total);  // the real world's checkpoints follow the simulation's
  ASSERT_TRUE(expected.count("results.json"));
  ASSERT_GT(total, sim_total + 5);
  const json results = json::parse(expected.at("results.json"));
  ASSERT_TRUE(results.contains("table2"));
  // Killed mid-way through the real world's "before" phase (its recorded
  // camera data is in the checkpoint), resumed and killed again between the
  // two robots' re-learning (the transferred agents are in the checkpoint),
  // then finished.
  const fs::path out = dir_ / "real";
  EXPECT_EQ(run(fresh(out, "both"), sim_total + 1).signal, SIGKILL);
  const json m = json::parse(slurp(out / "checkpoint" / "state.json"));
  ASSERT_FALSE(m.at("partial").is_null()) << m.dump();
  EXPECT_EQ(m["partial"]["step"], "real.before");
  EXPECT_EQ(run(resume(out), 5).signal, SIGKILL);
  const json m2 = json::parse(slurp(out / "checkpoint" / "state.json"));
  const std::string last = m2.at("partial").is_null() ? m2["finished"].back().get<std::string>()
                                                      : m2["partial"]["step"].get<std::string>();
  EXPECT_EQ(last, "real.relearn_passer") << m2.dump().substr(0, 400);
  const Outcome r = run(resume(out));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(outputs(out) == expected);
}

TEST_F(ResumeCli, FinishedRunSaysSoAndRedoesNothing) {
  const fs::path out = dir_ / "done";
  std::vector<std::string> args = fresh(out);
  args.erase(std::find(args.begin(), args.end(), "--no-report"));  // with the report
  ASSERT_EQ(run(args).rc, 0);
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_TRUE(complete(out));
  const auto before = outputs(out);
  const auto stamp = fs::last_write_time(out / "results.json");
  const Outcome r = run({"run", "--resume", out.string()});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("already finished"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(out / "results.json"), stamp);
  EXPECT_TRUE(outputs(out) == before);
}

TEST_F(ResumeCli, RefusalsExitTwoWithOneLine) {
  auto expect_refused = [&](const std::vector<std::string>& args, const std::string& names) {
    const Outcome r = run(args);
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("cvarl: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << "'" << names << "' not in: " << r.err;
  };
  const fs::path empty = dir_ / "empty";
  fs::create_directories(empty);
  expect_refused(resume(empty), "no checkpoint");
  expect_refused({"run", "--resume", (dir_ / "missing").string()}, "no checkpoint");
  expect_refused({"run", "--config", config_.string()}, "--resume");
  const fs::path out = dir_ / "edited";
  ASSERT_EQ(run(fresh(out), 6).signal, SIGKILL);
  {
    // A damaged agent inside the checkpoint (a Q table's "format" holding a
    // newline, as fuzz_qtable found): refused on one line naming the
    // checkpoint's file, and nothing written.
    const fs::path copy = dir_ / "damaged_agent";
    fs::copy(out, copy, fs::copy_options::recursive);
    std::vector<fs::path> steps;
    for (const auto& e : fs::recursive_directory_iterator(copy / "checkpoint")) {
      if (e.is_regular_file() && slurp(e.path()).find("\"cvarl.qtable\"") != std::string::npos) {
        steps.push_back(e.path());
      }
    }
    ASSERT_FALSE(steps.empty()) << "no checkpoint file holds a Q table after checkpoint 6";
    const fs::path step = *std::min_element(steps.begin(), steps.end());
    std::string text = slurp(step);
    text.replace(text.find("\"cvarl.qtable\""), 14, "\"cvarl.qta\\nble\"");
    std::ofstream(step, std::ios::trunc) << text;
    expect_refused(resume(copy), step.filename().string());
    EXPECT_FALSE(fs::exists(copy / "results.json"));
  }
  {
    // A manifest of another version: refused on one line naming it, the
    // version found and the one expected.
    const fs::path copy = dir_ / "old_manifest";
    fs::copy(out, copy, fs::copy_options::recursive);
    const fs::path state = copy / "checkpoint" / "state.json";
    json m = json::parse(slurp(state));
    ASSERT_EQ(m.at("version"), 2);
    m["version"] = 1;
    std::ofstream(state, std::ios::trunc) << m.dump();
    expect_refused(resume(copy),
                   state.string() + ": key 'version': unsupported version 1 (expected 2)");
    EXPECT_FALSE(fs::exists(copy / "results.json"));
  }
  {
    // A finished step's trial outcomes as positional arrays (not named
    // objects): refused on one line naming the step's file and the outcome.
    const fs::path copy = dir_ / "positional_outcomes";
    fs::copy(out, copy, fs::copy_options::recursive);
    fs::path step;
    for (const auto& e : fs::directory_iterator(copy / "checkpoint" / "steps")) {
      const json j = json::parse(slurp(e.path()));
      if (j.at("payload").contains("outcomes") && !j["payload"]["outcomes"].empty()) {
        step = e.path();
        break;
      }
    }
    ASSERT_FALSE(step.empty()) << "no finished step with outcomes after checkpoint 6";
    json j = json::parse(slurp(step));
    j["payload"]["outcomes"][0] = json::array({0, 1, 0, 500});
    std::ofstream(step, std::ios::trunc) << j.dump();
    expect_refused(resume(copy), step.string() + ": key 'outcomes[0]': expected an object");
    EXPECT_FALSE(fs::exists(copy / "results.json"));
  }
  expect_refused({"run", "--resume", out.string(), "--seed", "6"}, "--seed");
  expect_refused({"run", "--resume", out.string(), "--world", "both"}, "--world");
  expect_refused({"run", "--resume", out.string(), "--out", out.string()}, "--out");
  std::ofstream(out / "config.toml", std::ios::app) << "# edited\n";
  expect_refused(resume(out), "config.toml");
  EXPECT_FALSE(fs::exists(out / "results.json"));
}

}  // namespace
