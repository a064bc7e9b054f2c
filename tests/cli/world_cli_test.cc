// The program as a whole: `cvarl simulate` output and config errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct CliRun {
  int code = -1;
  std::string err;
};

// Each test has its own stderr file: ctest runs the tests of this file as
// separate processes at once, and a shared file mixed their messages.
CliRun run_cvarl(const std::string& args) {
  const std::string err_path = testing::TempDir() + "/world_cli_" +
                               testing::UnitTest::GetInstance()->current_test_info()->name() +
                               "_stderr.txt";
  const std::string cmd = std::string(CVARL_BINARY) + " -q " + args + " 2>" + err_path;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_path);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kConfig = std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml";

TEST(WorldCli, SimulateWritesTheDocumentedHeaderAndRows) {
  const std::string out = testing::TempDir() + "/sim.csv";
  std::remove(out.c_str());
  const CliRun r = run_cvarl("simulate --config " + kConfig +
                             " --seed 3 --episodes 2 --policy random --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = read(out);
  const std::string header = text.substr(0, text.find('\n'));
  const std::string expected =
      "episode,t,passer.u_v,passer.u_phi,shooter.u_v,shooter.u_phi,"
      "passer.ball.cx,passer.ball.cy,passer.ball.w,passer.ball.h,passer.ball.visible,"
      "passer.goal.c1x,passer.goal.c1y,passer.goal.c2x,passer.goal.c2y,passer.goal.c3x,"
      "passer.goal.c3y,passer.goal.c4x,passer.goal.c4y,passer.goal.cx,passer.goal.cy,"
      "passer.goal.area,passer.goal.visible,"
      "passer.shooter.cx,passer.shooter.cy,passer.shooter.w,passer.shooter.h,"
      "passer.shooter.heading,passer.shooter.visible,"
      "shooter.ball.cx,shooter.ball.cy,shooter.ball.w,shooter.ball.h,shooter.ball.visible,"
      "shooter.goal.c1x,shooter.goal.c1y,shooter.goal.c2x,shooter.goal.c2y,shooter.goal.c3x,"
      "shooter.goal.c3y,shooter.goal.c4x,shooter.goal.c4y,shooter.goal.cx,shooter.goal.cy,"
      "shooter.goal.area,shooter.goal.visible,"
      "shooter.passer.cx,shooter.passer.cy,shooter.passer.w,shooter.passer.h,"
      "shooter.passer.heading,shooter.passer.visible";
  EXPECT_EQ(header, expected);
  // Both episodes are present and every row has as many fields as the header.
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  const auto fields = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  int rows = 0;
  bool second_episode = false;
  while (std::getline(lines, line)) {
    ++rows;
    ASSERT_EQ(fields(line), fields(header)) << line;
    second_episode |= line.rfind("1,", 0) == 0;
  }
  EXPECT_GT(rows, 2);
  EXPECT_TRUE(second_episode);
  // Same seed, same bytes.
  const std::string out2 = testing::TempDir() + "/sim2.csv";
  ASSERT_EQ(run_cvarl("simulate --config " + kConfig + " --seed 3 --episodes 2 --out " + out2).code,
            0);
  EXPECT_EQ(read(out2), text);
}

TEST(WorldCli, UnknownConfigKeyExitsTwoNamingTheKey) {
  const std::string cfg = testing::TempDir() + "/bad_world.toml";
  {
    std::ofstream f(cfg);
    f << "[world.ball]\nradus = 0.1\n";
  }
  const CliRun r = run_cvarl("simulate --config " + cfg + " --episodes 1 --out " +
                             testing::TempDir() + "/x.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("world.ball.radus"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(WorldCli, BenchWorldPrintsStepsPerSecond) {
  const CliRun r = run_cvarl("bench world --steps 20000 --config " + kConfig + " > " +
                             testing::TempDir() + "/bench.txt");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read(testing::TempDir() + "/bench.txt").find("steps/s"), std::string::npos);
}

}  // namespace
