// Inputs found by fuzz_config (fuzz/, docs/reliability.md) in
// experiment::load_experiment_config, the reader of `cvarl run --config`
// and of a run directory's config.toml on --resume: each is an InputError
// of one line naming the file and line, never a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/experiment/config.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

std::string error_of(const testing::TempDir& dir, const std::string& name,
                     const std::string& text) {
  const auto path = dir.path() / name;
  std::ofstream(path, std::ios::binary) << text;
  try {
    load_experiment_config(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// toml++ quotes the character it choked on in its description, here the
// newline after a truncated 'true': the message was two lines.
TEST(ConfigFuzzRegression, AParseErrorQuotingANewlineIsOneLine) {
  testing::TempDir dir;
  const std::string crash = "[sysid]\nrder = t\n\n[learn]\ngamma = '.9\n";  // the fuzzer's input
  const std::string err = error_of(dir, "bool.toml", crash);
  EXPECT_EQ(err.rfind((dir.path() / "bool.toml").string() + ":2: ", 0), 0u) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  EXPECT_NE(err.find("\\x0a"), std::string::npos) << "the newline is shown escaped: " << err;
}

// An empty or comment-only file is refused, not read as the defaults (as
// the world's reader does; `cvarl run` used to check this itself first).
TEST(ConfigFuzzRegression, AnEmptyConfigIsRefused) {
  testing::TempDir dir;
  for (const char* text : {"", "# only a comment\n", "\n\n"}) {
    const std::string err = error_of(dir, "empty.toml", text);
    EXPECT_NE(err.find("empty.toml: the config is empty"), std::string::npos) << err;
  }
}

// configs/paper.toml with `from` replaced by `to` (once).
std::string paper_with(const std::string& from, const std::string& to) {
  std::ifstream in(testing::paper_config_path());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A string value not among a key's choices is quoted in the message; a
// newline in it (a TOML escape) made the message two lines (found by
// fuzz_config in baselines.methods: 'got "win\\...\n..."'). The same in
// every reader that quotes a choice: a [learn]/[baselines] string, a
// robot's role, the GL backend.
TEST(ConfigFuzzRegression, AChoiceHoldingANewlineIsQuotedOnOneLine) {
  testing::TempDir dir;
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {R"(methods = ["raw", "window")", R"(methods = ["raw", "win\ndow")", "baselines.methods"},
      {R"(role = "passer")", R"(role = "pas\nser")", "role"},
      {R"(gl = "auto")", R"(gl = "au\nto")", "real.gl"},
  };
  for (const Case& c : cases) {
    const std::string err = error_of(dir, "choice.toml", paper_with(c.from, c.to));
    EXPECT_EQ(err.rfind((dir.path() / "choice.toml").string() + ":", 0), 0u) << err;
    EXPECT_NE(err.find(c.key), std::string::npos) << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    EXPECT_NE(err.find("\\x0a"), std::string::npos) << "the newline is shown escaped: " << err;
  }
}

}  // namespace
}  // namespace cvarl::experiment
