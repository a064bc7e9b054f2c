// Inputs found by fuzz_config (fuzz/, docs/reliability.md), kept as
// regression tests of the config reader: each is a one-line InputError
// naming the file and line, never a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::world {
namespace {

std::string error_of_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  try {
    parse_config_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_one_line_naming(const std::string& err, const std::string& where) {
  EXPECT_EQ(err.rfind(where, 0), 0u) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
}

// toml++ 3.3.0 enters parse_key() on a character that cannot start a key
// (its debug assertion fired under the fuzzer); the release library reports
// a parse error, and so must cvarl.
TEST(ConfigFuzzRegression, ATableHeaderThatCannotStartAKey) {
  static const char kCrash[] =
      "[\0"
      "9sid]\nmax_lag = 3\nmax_order = 2\n\n[learn]\ngamma = 1.9\n";
  const std::string crash(kCrash, sizeof kCrash - 1);  // the fuzzer's input, NUL included
  const std::string dir = testing::TempDir() + "/";
  expect_one_line_naming(error_of_file("nul_header.toml", crash), dir + "nul_header.toml:1: ");
  expect_one_line_naming(error_of_file("triple.toml", "[[[1]]]\n"), dir + "triple.toml:1: ");
  expect_one_line_naming(error_of_file("eq.toml", "a = 1\n[[=\n"), dir + "eq.toml:2: ");
}

TEST(ConfigFuzzRegression, AnEmptyOrCommentOnlyFileIsNotTheDefaults) {
  const std::string dir = testing::TempDir() + "/";
  EXPECT_NE(error_of_file("empty.toml", "").find("empty.toml: the config is empty"),
            std::string::npos);
  EXPECT_NE(error_of_file("comments.toml", "# a\n\n  # b\n").find("the config is empty"),
            std::string::npos);
  EXPECT_EQ(error_of_file("one.toml", "[sysid]\n"), "");  // an empty table is content
}

}  // namespace
}  // namespace cvarl::world
