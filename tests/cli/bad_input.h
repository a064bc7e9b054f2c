// The fixture of the bad-input suite (bad_input_test.cc,
// bad_input_files_test.cc): a scratch directory per test and the contract
// every rejection must keep.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_run.h"

namespace cvarl::testing {

namespace fs = std::filesystem;

// Generous for a sanitizer build; a correct rejection takes well under 1 s.
constexpr int kTimeoutSeconds = 60;

// A bad input and what the one error line must mention.
struct Case {
  std::string what;   // for the failure message
  std::string args;   // after `cvarl -q`
  std::string names;  // a substring the error line must contain (file, key, flag)
};

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cvarl_bad_input_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a_directory");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path path(const std::string& name) const { return dir_ / name; }

  // Runs `cvarl -q <args>` and checks the contract; `out` is the output
  // path the command was given, which must not exist afterwards.
  void expect_rejected(const Case& c, const fs::path& out) {
    SCOPED_TRACE(c.what + ": cvarl " + c.args);
    fs::remove_all(out);
    const fs::path so = dir_ / "stdout.txt", se = dir_ / "stderr.txt";
    const std::string cmd = "timeout -k 5 " + std::to_string(kTimeoutSeconds) + " " +
                            std::string(CVARL_BINARY) + " -q " + c.args + " > " + so.string() +
                            " 2> " + se.string();
    const int status = std::system(cmd.c_str());
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::string err = slurp(se);
    EXPECT_NE(rc, 124) << "timed out after " << kTimeoutSeconds << " s";
    EXPECT_EQ(rc, 2) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_TRUE(!err.empty() && err.back() == '\n') << err;
    EXPECT_EQ(err.rfind("cvarl: error: ", 0), 0u) << err;
    EXPECT_NE(err.find(c.names), std::string::npos) << "'" << c.names << "' not in: " << err;
    EXPECT_FALSE(fs::exists(out)) << out << " was left behind";
    // No temporary of an atomic write either.
    if (fs::is_directory(out.parent_path())) {
      for (const auto& e : fs::directory_iterator(out.parent_path())) {
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
      }
    }
  }

  fs::path dir_;
};

// configs/paper.toml cut to a few trials, so that a config wrongly accepted
// ends in seconds instead of running the paper's budget into the timeout.
inline toml::table tiny_config() {
  toml::table root = toml::parse_file(std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml");
  root.insert_or_assign("sysid",
                        toml::table{{"estimate_trials", 6}, {"max_lag", 2}, {"max_order", 2}});
  root.insert_or_assign("schedule", toml::table{{"passer_trials", 4},
                                                {"shooter_trials", 4},
                                                {"curve_window", 2},
                                                {"relearn_trials", 0},
                                                {"restarts", 1},
                                                {"passer_again_trials", 0}});
  root.insert_or_assign(
      "evaluation",
      toml::table{{"sim_trials", 2}, {"real_before_trials", 1}, {"real_after_trials", 1}});
  root.insert_or_assign("baselines", toml::table{{"methods", toml::array{}}});
  root["world"].as_table()->insert_or_assign("step_limit", 300);
  return root;
}

inline std::string text_of(const toml::table& t) {
  std::ostringstream ss;
  ss << t << "\n";
  return ss.str();
}

// tiny_config() with table `section` (dotted, e.g. "world.ball") given `key`
// set to the raw TOML `value` (written as text so that nan and inf survive).
inline std::string tiny_with(const std::string& section, const std::string& key,
                             const std::string& value) {
  toml::table root = tiny_config();
  toml::table* t = &root;
  std::stringstream parts(section);
  for (std::string part; std::getline(parts, part, '.');) {
    if (!t->contains(part)) t->insert_or_assign(part, toml::table{});
    t = (*t)[part].as_table();
  }
  t->erase(key);
  // Re-parse the edited table with the raw value appended to its section.
  std::string text = text_of(root);
  const std::string header = "[" + section + "]\n";
  const std::size_t at = text.find(header);
  const std::string line = key + " = " + value + "\n";
  if (at == std::string::npos) return text + "\n" + header + line;
  return text.insert(at + header.size(), line);
}

// n rows of a valid two-column CSV.
inline std::string good_rows(int n) {
  std::string rows;
  for (int i = 0; i < n; ++i) {
    rows += std::to_string(i % 7) + "," + std::to_string((i * 13) % 11) + "\n";
  }
  return rows;
}

}  // namespace cvarl::testing
