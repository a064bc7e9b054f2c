// `cvarl identify` and `cvarl predict` as a user runs them: bad data exits 2
// with one line on stderr and writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/cli_run.h"
#include "cvarl/sysid/model.h"
#include "cvarl/sysid/random_system.h"

namespace {

namespace fs = std::filesystem;
using cvarl::testing::Outcome;

class SysidCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cvarl_sysid_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  Outcome run(const std::string& args) { return cvarl::testing::run_cvarl(args, dir_); }
  // A good record: a 2-input, 2-output random system of order 3, 3 episodes.
  fs::path good_csv() {
    const auto data = cvarl::sysid::simulate(cvarl::sysid::random_system(3, 2, 2, 5), 3, 800, 6);
    std::ostringstream s;
    s.precision(17);
    s << "episode,u1,u2,y1,y2\n";
    for (std::size_t k = 0; k < data.episodes.size(); ++k) {
      const auto& e = data.episodes[k];
      for (long t = 0; t < e.y.rows(); ++t) {
        s << k << "," << e.u(t, 0) << "," << e.u(t, 1) << "," << e.y(t, 0) << "," << e.y(t, 1)
          << "\n";
      }
    }
    return write("good.csv", s.str());
  }
  void expect_bad_input(const std::string& args) {
    const fs::path model = dir_ / "model.json";
    const Outcome r = run(args + " --save " + model.string());
    EXPECT_EQ(r.rc, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("cvarl: error: ", 0), 0u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(model));
  }
  fs::path dir_;
};

TEST_F(SysidCli, IdentifyThenPredictRecoversTheOrder) {
  const fs::path csv = good_csv(), model = dir_ / "m.json";
  Outcome r = run("identify --data " + csv.string() +
                  " --inputs u1,u2 --outputs y1,y2 --episode-column episode --max-lag 6 --save " +
                  model.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("<- chosen"), std::string::npos) << r.out;
  const auto m = cvarl::sysid::load_model(model);
  EXPECT_EQ(m.n, 3);
  EXPECT_EQ(m.input_names, (std::vector<std::string>{"u1", "u2"}));
  r = run("predict --model " + model.string() + " --data " + csv.string() +
          " --episode-column episode --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double floor = cvarl::sysid::random_system(3, 2, 2, 5).R.trace() / 2;
  EXPECT_LT(j["one_step_total"].get<double>(), 1.1 * floor);
  EXPECT_EQ(j["samples"].get<long>(), 3 * 800);  // every sample of every episode
  for (const char* key : {"one_step_fit", "free_run_fit"}) {
    ASSERT_EQ(j[key].size(), 2u) << key;
    const double mean = (j[key][0].get<double>() + j[key][1].get<double>()) / 2;
    EXPECT_DOUBLE_EQ(j[std::string(key) + "_mean"].get<double>(), mean) << key;
    EXPECT_LT(j[key][0].get<double>(), 100.0) << key;
  }
  // The one-step predictor uses the outputs, the free run does not.
  EXPECT_GT(j["one_step_fit_mean"].get<double>(), j["free_run_fit_mean"].get<double>());
  EXPECT_GT(j["free_run_fit_mean"].get<double>(), 0.0);
  r = run("predict --model " + model.string() + " --data " + csv.string() +
          " --episode-column episode");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("free-run fit %"), std::string::npos) << r.out;
  r = run("identify --json --data " + csv.string() +
          " --inputs u1,u2 --outputs y1,y2 --episode-column episode --max-lag 4");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto k = nlohmann::json::parse(r.out);
  EXPECT_EQ(k["chosen"]["n"].get<int>(), 3);
  const int l = k["chosen"]["l"].get<int>();
  EXPECT_EQ(k["lags"].size(), 4u);                                     // l = 1..4
  EXPECT_EQ(k["candidates"].size(), static_cast<std::size_t>(2 * l));  // n <= l q
  EXPECT_EQ(k["lag_at_cap"].get<bool>(), l == 4);
}

TEST_F(SysidCli, ClosedLoopFlagCorrectsTheFuture) {
  const fs::path csv = good_csv();
  const std::string args = "identify --data " + csv.string() +
                           " --inputs u1,u2 --outputs y1,y2 --episode-column episode --max-lag 6";
  Outcome r = run(args + " --closed-loop");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("# closed loop: future outputs corrected by the ARX predictor"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(run(args).out.find("# closed loop"), std::string::npos);
  r = run(args + " --closed-loop --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["closed_loop"].get<bool>());
  EXPECT_EQ(j["chosen"]["n"].get<int>(), 3);  // open-loop data: the true order either way
  EXPECT_FALSE(nlohmann::json::parse(run(args + " --json").out)["closed_loop"].get<bool>());
  expect_bad_input(args + " --closed-loop=maybe");
}

TEST_F(SysidCli, BadDataExitsTwoWithOneLineAndWritesNothing) {
  const std::string io = " --inputs u --outputs y --max-lag 2";
  std::string rows;
  for (int i = 0; i < 100; ++i)
    rows += std::to_string(i % 7) + "," + std::to_string((i * 13) % 11) + "\n";
  expect_bad_input("identify --data " + write("empty.csv", "").string() + io);
  expect_bad_input("identify --data " + write("nan.csv", "u,y\n" + rows + "1,nan\n").string() + io);
  expect_bad_input("identify --data " + write("inf.csv", "u,y\n" + rows + "inf,1\n").string() + io);
  expect_bad_input("identify --data " + write("text.csv", "u,y\n" + rows + "1,abc\n").string() +
                   io);
  expect_bad_input("identify --data " + write("ragged.csv", "u,y\n" + rows + "1,2,3\n").string() +
                   io);
  expect_bad_input("identify --data " + write("ok.csv", "u,y\n" + rows).string() +
                   " --inputs u --outputs zz");
  expect_bad_input("identify --data " + (dir_ / "ok.csv").string() + io + " --episode-column ep");
  expect_bad_input("identify --data " + write("short.csv", "u,y\n1,2\n2,3\n3,1\n").string() + io);
  std::string constant;
  for (int i = 0; i < 100; ++i) constant += std::to_string(i % 7) + ",4.5\n";
  expect_bad_input("identify --data " + write("const.csv", "u,y\n" + constant).string() + io);
  expect_bad_input("identify --data " + (dir_ / "missing.csv").string() + io);
  expect_bad_input("identify --data " + (dir_ / "ok.csv").string() + io + " --max-lag 0");
}

TEST_F(SysidCli, PredictRejectsBadModelsAndDataWithoutTheModelsColumns) {
  const fs::path csv = good_csv(), model = dir_ / "m.json";
  ASSERT_EQ(run("identify --data " + csv.string() +
                " --inputs u1,u2 --outputs y1,y2 --max-lag 3 --save " + model.string())
                .rc,
            0);
  const fs::path other = write("other.csv", "a,b\n1,2\n2,3\n");
  for (const std::string& args :
       {"predict --model " + model.string() + " --data " + other.string(),
        "predict --model " + write("bad.json", "{\"l\": 1}").string() + " --data " + csv.string(),
        "predict --model " + write("junk.json", "not json").string() + " --data " + csv.string()}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.rc, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

}  // namespace
