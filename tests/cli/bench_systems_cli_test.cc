// `cvarl bench systems`: the benchmark class's records and true models as
// files, exactly the training records tests/sysid/class_systems_test.cc
// draws, the same bytes for the same set, and bad arguments refused with one
// line and nothing written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/cli_run.h"
#include "cvarl/core/csv.h"
#include "cvarl/sysid/model.h"
#include "cvarl/sysid/random_system.h"

namespace {

namespace fs = std::filesystem;
using cvarl::testing::Outcome;
using cvarl::testing::slurp;

class BenchSystemsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cvarl_bench_systems_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome run(const std::string& args) { return cvarl::testing::run_cvarl(args, dir_); }
  fs::path dir_;
};

TEST_F(BenchSystemsCli, WritesTheTestsTrainingRecordsAndTrueModels) {
  const fs::path out = dir_ / "set2";
  const Outcome r = run("bench systems --set 2 --out " + out.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 12) << r.out;
  for (int i = 0; i < 12; ++i) {
    const std::uint64_t seed = cvarl::sysid::class_seed(2, i);
    const cvarl::sysid::ClassSystem c = cvarl::sysid::class_system(seed);
    const cvarl::sysid::Model& s = c.system;
    const std::string stem = "system-" + std::to_string(i);
    EXPECT_NE(r.out.find(stem + " n=" + std::to_string(s.n) + " m=" + std::to_string(s.m) +
                         " q=" + std::to_string(s.q) + " N=" + std::to_string(c.rows) + " "),
              std::string::npos)
        << r.out;
    const cvarl::CsvTable table = cvarl::read_csv(out / (stem + ".csv"));
    ASSERT_EQ(table.rows(), static_cast<std::size_t>(c.rows)) << stem;
    ASSERT_EQ(table.columns.size(), static_cast<std::size_t>(s.m + s.q)) << stem;
    EXPECT_EQ(table.columns.front(), "u1");
    EXPECT_EQ(table.columns.back(), "y" + std::to_string(s.q));
    // Every number read back is the very double the test identifies on.
    const cvarl::sysid::Dataset train = cvarl::sysid::class_training_record(c, seed);
    const auto& e = train.episodes.front();
    for (int col = 0; col < s.m + s.q; ++col) {
      const auto& column = table.data[static_cast<std::size_t>(col)];
      for (long t = 0; t < c.rows; ++t) {
        const double want = col < s.m ? e.u(t, col) : e.y(t, col - s.m);
        ASSERT_EQ(column[static_cast<std::size_t>(t)], want)
            << stem << " col " << col << " t " << t;
      }
    }
    const cvarl::sysid::Model truth = cvarl::sysid::load_model(out / (stem + ".truth.json"));
    EXPECT_EQ(truth.n, s.n);
    EXPECT_EQ(truth.A, s.A) << stem;
    EXPECT_EQ(truth.K, s.K) << stem;
    EXPECT_EQ(truth.R, s.R) << stem;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 24);
}

TEST_F(BenchSystemsCli, SameSetSameBytesOtherSetOtherRecords) {
  ASSERT_EQ(run("bench systems --set 5 --out " + (dir_ / "a").string()).rc, 0);
  ASSERT_EQ(run("bench systems --set 5 --out " + (dir_ / "b").string()).rc, 0);
  ASSERT_EQ(run("bench systems --set 6 --out " + (dir_ / "c").string()).rc, 0);
  for (const char* name : {"system-0.csv", "system-11.csv", "system-3.truth.json"}) {
    const std::string a = slurp(dir_ / "a" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, slurp(dir_ / "b" / name)) << name;
    EXPECT_NE(a, slurp(dir_ / "c" / name)) << name;
  }
}

TEST_F(BenchSystemsCli, BadArgumentsExitTwoWithOneLineAndWriteNothing) {
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "x\n";
  const fs::path out = dir_ / "never";
  for (const std::string& args :
       {"bench systems --out " + out.string(), "bench systems --set -1 --out " + out.string(),
        "bench systems --set x --out " + out.string(),
        "bench systems --set 1.5 --out " + out.string(),
        "bench systems --set 99999999999 --out " + out.string(),
        "bench systems --set 1 --steps 5 --out " + out.string(),
        "bench world --set 1 --out " + out.string(), "bench systems --set 1 --out " + file.string(),
        "bench systems --set 1 --out " + (file / "sub").string()}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.rc, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("cvarl: error: ", 0), 0u) << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  EXPECT_EQ(slurp(file), "x\n");
}

}  // namespace
