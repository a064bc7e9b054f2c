// Inputs found by fuzz_agent and fuzz_qtable (fuzz/, docs/reliability.md)
// in the file readers of learn/: two open findings, so both tests are
// DISABLED until src/learn is fixed (it was under another engineer's work
// when they were found). Enable each with its fix and drop its waiver in
// fuzz/ (named in the test).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/learn/json_util.h"
#include "cvarl/learn/modular_agent.h"
#include "cvarl/learn/q_table.h"

namespace cvarl::learn {
namespace {

nlohmann::json corpus_agent() {
  std::ifstream in(std::string(CVARL_SOURCE_DIR) +
                   "/fuzz/corpus/agent/raw_passer.modular_agent.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

// Module::from_json passes its `where` (the file and the module's key) to
// none of Module::make's errors, so a module whose "dims" disagree with its
// quantiser is refused with a message that does not name the file.
// Waiver: fuzz/agent_fuzz.cc, known_unnamed_dims_error.
TEST(AgentFuzzRegression, DISABLED_ModuleDimsThatDisagreeWithItsQuantiserNameTheFile) {
  nlohmann::json j = corpus_agent();
  // The valid agent loads; one index too many in a module's dims must not.
  ASSERT_NO_THROW(ModularAgent::from_json(j, "agent.json"));
  j["modules"][0]["dims"].push_back(0);
  try {
    ModularAgent::from_json(j, "agent.json");
    FAIL() << "loaded a module with more dims than its quantiser reads";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("agent.json: modules[0]", 0), 0u) << msg;
    EXPECT_NE(msg.find("dims"), std::string::npos) << msg;
  }
}

// The readers quote strings of the file without core/printable.h: a
// "format" or a quantiser "method" holding a newline (the JSON escape) made
// a message of two lines (fuzz_qtable: "... got \"cvarl.qta\\...\nble\"").
// Waiver: fuzz/fuzz_support.h, without_strings_of.
TEST(AgentFuzzRegression, DISABLED_StringsOfTheFileAreQuotedOnOneLine) {
  const auto one_line_error = [](auto&& load) {
    try {
      load();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  nlohmann::json q = parse_json(R"({"format": "cvarl.qta\nble", "version": 1})", "q.json");
  std::string err = one_line_error([&] { QTable::from_json(q, "q.json"); });
  EXPECT_EQ(err.rfind("q.json: key 'format'", 0), 0u) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;

  nlohmann::json agent = corpus_agent();
  agent["modules"][0]["quantiser"]["method"] = "equal\nwidth";
  err = one_line_error([&] { ModularAgent::from_json(agent, "agent.json"); });
  EXPECT_EQ(err.rfind("agent.json", 0), 0u) << err;
  EXPECT_NE(err.find("method"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
}

}  // namespace
}  // namespace cvarl::learn
