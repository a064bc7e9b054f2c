// Inputs found by fuzz_config (fuzz/, docs/reliability.md), kept as
// regression tests of the config reader: each is a one-line InputError
// naming the file and line, never a crash.
#include <gtest/gtest.h>
#include <toml++/toml.h>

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

// UTF-8 of a code point below U+10000.
std::string utf8(char32_t c) {
  std::string s;
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
  return s;
}

// toml++ 3.3.0 asks is_non_ascii_horizontal_whitespace() about a non-ASCII
// character where whitespace may stand, and for most code points in
// U+00A1..U+2E67 that function runs into TOML_UNREACHABLE
// (__builtin_unreachable: undefined behaviour; found by fuzz_config with the
// two bytes CC 96 = U+0316; marzer/tomlplusplus issues 190 and 295, fixed
// upstream by pull request 305, which returns false there). The compiled
// library cvarl links answers "not whitespace", and so a parse error. This
// checks that for every code point of the Basic Multilingual Plane in the
// two places the fuzzer found (the start of the document, after a value):
// a one-line error naming the line, or, for the few that toml++ takes for
// whitespace (U+00A0, U+1680, U+180E, U+2000..U+200B, U+202F, U+205F,
// U+2060, U+3000, U+FEFF), the document parsed as without them. (The
// sanitizer build leaves this function unchecked: cmake/sanitizer-ignorelist.txt.)
TEST(ConfigFuzzRegression, EveryNonAsciiCharacterWhereWhitespaceMayStandIsAnErrorOrWhitespace) {
  const std::string dir = testing::TempDir() + "/";
  expect_one_line_naming(error_of_file("u0316.toml", "\xcc\x96"), dir + "u0316.toml:1: ");
  auto whitespace = [](char32_t c) {
    return c == 0xA0 || c == 0x1680 || c == 0x180E || (c >= 0x2000 && c <= 0x200B) || c == 0x202F ||
           c == 0x205F || c == 0x2060 || c == 0x3000 || c == 0xFEFF;
  };
  int errors = 0, accepted = 0;
  for (char32_t c = 0x80; c < 0x10000; ++c) {
    if (c >= 0xD800 && c <= 0xDFFF) continue;  // surrogates are not characters
    for (const std::string& doc : {utf8(c) + "a = 1\n", "a = 1" + utf8(c) + "\n"}) {
      try {
        const toml::table t = toml::parse(std::string_view(doc), std::string_view("doc.toml"));
        ASSERT_TRUE(whitespace(c)) << "U+" << std::hex << static_cast<unsigned>(c) << " accepted";
        ASSERT_EQ(t["a"].value<int>(), 1) << std::hex << static_cast<unsigned>(c);
        ++accepted;
      } catch (const toml::parse_error& e) {
        ASSERT_EQ(e.source().begin.line, 1u) << std::hex << static_cast<unsigned>(c);
        ++errors;
      }
    }
  }
  EXPECT_EQ(errors + accepted, 2 * (0x10000 - 0x80 - 0x800));  // every code point, both places
  EXPECT_GT(errors, 2 * 63000);
  EXPECT_LE(accepted, 2 * 20);
}

}  // namespace
}  // namespace cvarl::world
