// `cvarl sweep` with the local engine on tests/data/sweep-tiny.toml (a few
// dozen simulation trials): seeds x grid points become the tasks, in order,
// each with its effective config; a bad --set, --grid or --seeds exits 2
// with one line and writes nothing; a sweep whose tasks were killed resumes
// them from their checkpoints and skips the finished ones; the same sweep
// twice gives the same summary bytes. The Slurm engine against stand-ins
// for sbatch and squeue that run the array tasks of the job script at once
// (the real Slurm: scripts/test-slurm.sh): the script's options, a killed
// array resubmitted by --wait and resumed, the summary the local one's.
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/cli_run.h"

namespace {

namespace fs = std::filesystem;
using cvarl::testing::Outcome;
using cvarl::testing::run_cvarl;
using cvarl::testing::slurp;

const std::string kTiny = std::string(CVARL_SOURCE_DIR) + "/tests/data/sweep-tiny.toml";

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cvarl_sweep_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome sweep(const std::string& args) {
    return run_cvarl("-q sweep --config " + kTiny + " --world sim --no-report --jobs 2 " + args,
                     dir_);
  }

  fs::path dir_;
};

TEST_F(SweepCli, SeedsTimesGridPointsInOrderWithTheirConfigs) {
  const Outcome dry = sweep(
      "--seeds 1-2,5 --grid learn.lambda=0,0.5 --grid "
      "learn.transfer='\"keep\",\"mode\"' --dry-run --out " +
      (dir_ / "s").string());
  ASSERT_EQ(dry.rc, 0) << dry.err;
  EXPECT_FALSE(fs::exists(dir_ / "s"));  // a dry run writes nothing
  std::vector<std::string> lines;
  for (size_t a = 0, b; (b = dry.out.find('\n', a)) != std::string::npos; a = b + 1) {
    lines.push_back(dry.out.substr(a, b - a));
  }
  ASSERT_EQ(lines.size(), 12u);  // 3 seeds x 2 x 2 points, the first --grid outermost
  EXPECT_EQ(lines[0],
            "learn.lambda=0,learn.transfer=keep/seed1\t1\tlearn.lambda=0, learn.transfer=\"keep\"");
  EXPECT_EQ(lines[2].substr(0, lines[2].find('\t')), "learn.lambda=0,learn.transfer=keep/seed5");
  EXPECT_EQ(lines[3].substr(0, lines[3].find('\t')), "learn.lambda=0,learn.transfer=mode/seed1");
  EXPECT_EQ(lines[11].substr(0, lines[11].find('\t')),
            "learn.lambda=0.5,learn.transfer=mode/seed5");

  // A real sweep of 2 points x 1 seed: each task's config has its point's
  // value and the --set, and its run used that config.
  const fs::path out = dir_ / "g";
  const Outcome r =
      sweep("--seeds 3 --set schedule.curve_window=20 --grid learn.bins=3,5 --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  for (int bins : {3, 5}) {
    const fs::path task = out / ("learn.bins=" + std::to_string(bins)) / "seed3";
    const toml::table cfg = toml::parse_file((task / "task.toml").string());
    EXPECT_EQ(cfg["learn"]["bins"].value<int>(), bins);
    EXPECT_EQ(cfg["schedule"]["curve_window"].value<int>(), 20);
    EXPECT_EQ(cfg["schedule"]["passer_trials"].value<int>(), 40);  // the rest is the config's
    const toml::table ran = toml::parse_file((task / "config.toml").string());
    EXPECT_EQ(ran["learn"]["bins"].value<int>(), bins);
    EXPECT_EQ(nlohmann::json::parse(slurp(task / "results.json"))["seed"], 3);
  }
  const nlohmann::json manifest = nlohmann::json::parse(slurp(out / "sweep.json"));
  ASSERT_EQ(manifest["tasks"].size(), 2u);
  EXPECT_EQ(manifest["tasks"][1]["dir"], "learn.bins=5/seed3");
  EXPECT_EQ(manifest["tasks"][1]["state"], "done");
  const std::string summary = slurp(out / "summary.md");
  EXPECT_NE(summary.find("## learn.bins=3 (the reference)"), std::string::npos) << summary;
  EXPECT_NE(summary.find("## learn.bins=5\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("Paired by seed against 1 runs"), std::string::npos) << summary;
}

// A grid over one element of an array of tables: the keeper's top speed
// (the second [[world.robots]], index 1) in the keeper scene.
TEST_F(SweepCli, AGridOverTheKeepersTopSpeedSetsThatRobotOnly) {
  const std::string keeper = std::string(CVARL_SOURCE_DIR) + "/tests/data/sweep-keeper-tiny.toml";
  const fs::path out = dir_ / "k";
  const Outcome r = run_cvarl("-q sweep --config " + keeper +
                                  " --world sim --no-report --jobs 2 --seeds 2 --grid "
                                  "world.robots.1.top_speed=0.0,0.5 --out " + out.string(),
                              dir_);
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* speed : {"0.0", "0.5"}) {
    const fs::path task = out / (std::string("world.robots.1.top_speed=") + speed) / "seed2";
    const toml::table ran = toml::parse_file((task / "config.toml").string());
    const toml::array* robots = ran["world"]["robots"].as_array();
    ASSERT_NE(robots, nullptr) << task;
    ASSERT_EQ(robots->size(), 2u);
    EXPECT_EQ((*robots->get(1)->as_table())["top_speed"].value<double>(), std::stod(speed));
    EXPECT_EQ((*robots->get(0)->as_table())["top_speed"].value<double>().value_or(0.5), 0.5);
    EXPECT_TRUE(fs::exists(task / "results.json")) << task;
  }
  const Outcome bad = run_cvarl("-q sweep --config " + keeper +
                                    " --world sim --seeds 1 --set world.robots.2.top_speed=0 --out " +
                                    (dir_ / "b").string(),
                                dir_);
  EXPECT_EQ(bad.rc, 2) << bad.err;
  EXPECT_NE(bad.err.find("world.robots has no table 2 in the config (2 entries)"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "b"));
}

TEST_F(SweepCli, BadSetGridOrSeedsExit2WithOneLineAndWriteNothing) {
  const struct {
    std::string args, says;
  } cases[] = {
      {"--seeds 1-2 --set learn.gama=0.5", "unknown key learn.gama"},
      {"--seeds 1-2 --set learn.gamma=1.5", "--set learn.gamma=1.5: learn.gamma: must be in"},
      {"--seeds 1-2 --set learn.transfer=mode",
       "--set learn.transfer=mode: the value is not a TOML value"},
      {"--seeds 1-2 --set nosuchtable.key=1", "--set nosuchtable.key=1: unknown key nosuchtable"},
      {"--seeds 1-2 --set learn=1", "--set learn=1: learn: expected a table"},
      {"--seeds 1-2 --set learn.bins", "expected table.key=value"},
      {"--seeds 1-2 --grid learn.bins=4,0", "--grid learn.bins=0: learn.bins: must be in"},
      {"--seeds 1-2 --grid learn.bins=4,4", "the value 4 is given twice"},
      {"--seeds 1-2 --grid learn.bins=4,5 --set learn.bins=3", "also given by another --set"},
      {"--seeds 1-2 --set world.goal.width=3.5",
       "world.goal.width: must be smaller than field.width"},
      {"--seeds 2-1", "--seeds 2-1: 2-1 is empty"},
      {"--seeds 1,x", "--seeds 1,x: expected seeds like 1-16"},
      {"--seeds 1,1", "seed 1 is given twice"},
  };
  for (const auto& c : cases) {
    const fs::path out = dir_ / "s";
    const Outcome r = sweep(c.args + " --out " + out.string());
    EXPECT_EQ(r.rc, 2) << c.args << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

TEST_F(SweepCli, KilledTasksResumeFinishedOnesAreSkippedSummaryIsTheSameBytes) {
  // The uninterrupted sweep.
  const fs::path clean = dir_ / "clean";
  const Outcome a = sweep("--seeds 1-2 --checkpoint-every 10 --out " + clean.string());
  ASSERT_EQ(a.rc, 0) << a.err;
  const std::string summary = slurp(clean / "summary.md");
  EXPECT_NE(summary.find("# cvarl summary: 2 runs, seeds 1, 2"), std::string::npos) << summary;
  // The report form: the same tables as HTML.
  const std::string page = slurp(clean / "summary.html");
  EXPECT_NE(page.find("<h1>cvarl summary: 2 runs, seeds 1, 2"), std::string::npos) << page;
  EXPECT_NE(page.find("<table>"), std::string::npos) << page;
  EXPECT_EQ(page.find("|---|"), std::string::npos) << "a Markdown table left unrendered";

  // The same sweep with every task killed (SIGKILL) after its 3rd checkpoint:
  // exit 1, no results, then the same command again resumes them.
  const fs::path killed = dir_ / "killed";
  const std::string args = "--seeds 1-2 --checkpoint-every 10 --out " + killed.string();
  ::setenv("CVARL_TEST_KILL_AT", "3", 1);
  const Outcome k = sweep(args);
  ::unsetenv("CVARL_TEST_KILL_AT");
  EXPECT_EQ(k.rc, 1) << k.err;
  EXPECT_NE(k.err.find("2 of 2 tasks did not finish"), std::string::npos) << k.err;
  EXPECT_FALSE(fs::exists(killed / "seed1" / "results.json"));
  EXPECT_FALSE(fs::exists(killed / "summary.md"));
  const Outcome st = run_cvarl("sweep --status " + killed.string(), dir_);
  EXPECT_EQ(st.rc, 0) << st.err;
  EXPECT_NE(st.out.find("2 tasks (local engine): 2 failed"), std::string::npos) << st.out;

  const Outcome resumed = sweep(args);
  ASSERT_EQ(resumed.rc, 0) << resumed.err;
  const std::string log = slurp(killed / "seed1" / "task.log");
  EXPECT_NE(log.find("run --resume " + (killed / "seed1").string()), std::string::npos) << log;
  EXPECT_EQ(slurp(killed / "summary.md"), summary);
  EXPECT_EQ(slurp(killed / "summary.html"), page);
  for (const char* s : {"seed1", "seed2"}) {
    EXPECT_EQ(slurp(killed / s / "results.json"), slurp(clean / s / "results.json")) << s;
  }

  // Again: nothing left to run, nothing run.
  const auto stamp = fs::last_write_time(killed / "seed2" / "results.json");
  const Outcome again =
      run_cvarl("sweep --config " + kTiny + " --world sim --no-report " + args, dir_);
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.err.find("2 tasks, 2 done; running 0"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(killed / "seed1" / "task.log"), log);
  EXPECT_EQ(fs::last_write_time(killed / "seed2" / "results.json"), stamp);
  EXPECT_EQ(slurp(killed / "summary.md"), summary);

  // Another plan into the same directory is refused.
  const Outcome other = sweep("--seeds 1-3 --checkpoint-every 10 --out " + killed.string());
  EXPECT_EQ(other.rc, 2) << other.err;
  EXPECT_NE(other.err.find("holds another sweep"), std::string::npos) << other.err;
}

// sbatch --parsable --array=LIST SCRIPT: runs SCRIPT for every index of
// LIST in turn, then prints the job id; squeue: an empty queue.
void write_fake_slurm(const fs::path& bin) {
  fs::create_directories(bin);
  std::ofstream(bin / "sbatch") << R"SH(#!/bin/bash
set -u
n=$(( $(cat "$(dirname "$0")/jobs" 2>/dev/null || echo 0) + 1 ))
echo $n >"$(dirname "$0")/jobs"
echo "$*" >>"$(dirname "$0")/sbatch.log"
list=${2#--array=}
for part in ${list//,/ }; do
  for i in $(seq ${part%-*} ${part#*-}); do
    SLURM_ARRAY_JOB_ID=$n SLURM_ARRAY_TASK_ID=$i bash "$3" >/dev/null 2>&1
  done
done
echo $n
)SH";
  std::ofstream(bin / "squeue") << "#!/bin/sh\nexit 0\n";
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  fs::permissions(bin / "squeue", fs::perms::owner_all);
}

TEST_F(SweepCli, SlurmArrayKilledTasksAreResubmittedAndResume) {
  const fs::path bin = dir_ / "bin";
  write_fake_slurm(bin);
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", (bin.string() + ":" + path).c_str(), 1);
  const fs::path out = dir_ / "slurm";
  const std::string args = "--seeds 1-2 --checkpoint-every 10 --out ";
  // Every array task kills itself after its 3rd checkpoint.
  ::setenv("CVARL_TEST_KILL_AT", "3", 1);
  const Outcome submit =
      sweep(args + out.string() + " --engine slurm --mem 700M --time 0:05:00 --partition short");
  ::unsetenv("CVARL_TEST_KILL_AT");
  EXPECT_EQ(submit.rc, 0) << submit.err;
  const std::string script = slurp(out / "sweep.sbatch");
  for (const char* line :
       {"#SBATCH --array=0-1\n", "#SBATCH --mem=700M\n", "#SBATCH --time=0:05:00\n",
        "#SBATCH --partition=short\n", "#SBATCH --cpus-per-task=1\n"}) {
    EXPECT_NE(script.find(line), std::string::npos) << line << script;
  }
  EXPECT_FALSE(fs::exists(out / "seed1" / "results.json"));
  const Outcome st = run_cvarl("sweep --status " + out.string(), dir_);
  EXPECT_NE(st.out.find("2 tasks (slurm engine, Slurm jobs 1): 2 failed"), std::string::npos)
      << st.out;

  const Outcome wait = run_cvarl("-q sweep --wait " + out.string() + " --poll 0.1", dir_);
  ::setenv("PATH", path.c_str(), 1);
  ASSERT_EQ(wait.rc, 0) << wait.err;
  EXPECT_EQ(slurp(bin / "sbatch.log"), "--parsable --array=0-1 " + (out / "sweep.sbatch").string() +
                                           "\n--parsable --array=0-1 " +
                                           (out / "sweep.sbatch").string() + "\n");
  const std::string log = slurp(out / "seed2" / "task.log");
  EXPECT_NE(log.find("array task 2_1 on "), std::string::npos) << log;
  EXPECT_NE(log.find("run --resume " + fs::absolute(out / "seed2").string()), std::string::npos)
      << log;
  EXPECT_EQ(slurp(out / "seed2" / "task.state"), "exit 0\n");

  const fs::path local = dir_ / "local";
  const Outcome l = sweep(args + local.string());
  ASSERT_EQ(l.rc, 0) << l.err;
  EXPECT_EQ(slurp(out / "summary.md"), slurp(local / "summary.md"));
  EXPECT_FALSE(slurp(local / "summary.md").empty());
}

}  // namespace
