// Inputs found by fuzz_agent and fuzz_qtable (fuzz/, docs/reliability.md)
// in the file readers of learn/, and the neighbouring defects the fixes
// turned up: every error names the file first and is one line, whatever
// strings the file holds, and no size in a file allocates more than the
// file holds.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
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

// Found by fuzz_agent: Module::from_json passed its `where` (the file and the
// module's key) to none of Module::make's errors, so a module whose "dims"
// disagree with its quantiser was refused with a message that did not name
// the file.
TEST(AgentFuzzRegression, ModuleDimsThatDisagreeWithItsQuantiserNameTheFile) {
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

std::string error_of(const std::function<void()>& load) {
  try {
    load();
  } catch (const InputError& e) {
    return std::string(e.what());
  }
  return std::string("(no error)");
}

// Found by fuzz_qtable and fuzz_agent: the readers quoted strings of the
// file without core/printable.h, so a "format" or a quantiser "method"
// holding a newline (the JSON escape) made a message of two lines
// (fuzz_qtable: "... got \"cvarl.qta\\...\nble\"").
TEST(AgentFuzzRegression, StringsOfTheFileAreQuotedOnOneLine) {
  nlohmann::json q = parse_json(R"({"format": "cvarl.qta\nble", "version": 1})", "q.json");
  std::string err = error_of([&] { QTable::from_json(q, "q.json"); });
  EXPECT_EQ(err.rfind("q.json: key 'format'", 0), 0u) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;

  nlohmann::json agent = corpus_agent();
  agent["modules"][0]["quantiser"]["method"] = "equal\nwidth";
  err = error_of([&] { ModularAgent::from_json(agent, "agent.json"); });
  EXPECT_EQ(err.rfind("agent.json", 0), 0u) << err;
  EXPECT_NE(err.find("method"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;

  // A schedule's "kind".
  agent = corpus_agent();
  agent["modules"][0]["learner"]["options"]["alpha"]["kind"] = "visit\ncount";
  err = error_of([&] { ModularAgent::from_json(agent, "agent.json"); });
  EXPECT_EQ(err.rfind("agent.json: modules[0]", 0), 0u) << err;
  EXPECT_NE(err.find("'kind'"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;

  // A module's "name" is part of every later message about the module.
  agent = corpus_agent();
  agent["modules"][1]["name"] = "av\noid";
  agent["modules"][1]["dims"].push_back(0);
  err = error_of([&] { ModularAgent::from_json(agent, "agent.json"); });
  EXPECT_EQ(err.rfind("agent.json: modules[1]: module 'av\\x0aoid': key 'dims'", 0), 0u) << err;
}

// Found with the fix above: the checks of the ModularAgent constructor
// (margins that do not fit the modules) named "modular agent", not the file.
TEST(AgentFuzzRegression, CoordinationChecksNameTheFile) {
  nlohmann::json agent = corpus_agent();
  agent["options"]["module_margins"] = {0.1};  // two modules
  const std::string err = error_of([&] { ModularAgent::from_json(agent, "agent.json"); });
  EXPECT_EQ(err.rfind("agent.json: ", 0), 0u) << err;
  EXPECT_NE(err.find("'module_margins'"), std::string::npos) << err;
}

// Huge sizes: a learner whose sizes were allocated before its rows were
// read would ask, with "num_states": 2^31 - 1 and no rows, for 2^49 bytes
// of visit counts (std::bad_alloc, not an InputError; through `cvarl run
// --resume` an internal error, exit 1).
TEST(AgentFuzzRegression, HugeLearnerSizesWithoutRowsAreAnInputError) {
  nlohmann::json agent = corpus_agent();
  nlohmann::json& learner = agent["modules"][0]["learner"];
  learner["num_states"] = 2147483647;
  learner["num_actions"] = 65536;
  learner["visits"] = nlohmann::json::array();
  const std::string err = error_of([&] { ModularAgent::from_json(agent, "agent.json"); });
  EXPECT_EQ(err.rfind("agent.json: modules[0]: module 'pass': learner: key 'visits'", 0), 0u)
      << err;
}

}  // namespace
}  // namespace cvarl::learn
