// libFuzzer target: the agent files of learn/ (TabularAgent, ModularAgent
// and the Quantiser inside both), chosen by the file's "format" key as a
// reader of a run's agents/ folder would. An agent that loads must act on a
// state vector without reading outside its tables, and round-trip exactly.
#include <vector>

#include "cvarl/core/json_reader.h"
#include "cvarl/learn/modular_agent.h"
#include "cvarl/learn/tabular_agent.h"
#include "fuzz_support.h"

namespace {

using cvarl::fuzz::check;
using nlohmann::json;

void tabular(const json& j, const std::string& source) {
  const auto a = cvarl::learn::TabularAgent::from_json(j, source);
  const std::vector<double> x(static_cast<std::size_t>(a.quantiser().input_dim()), 0.0);
  const int s = a.state(x.data());
  check(s >= 0 && s < a.q().num_states(), "the state indexes the Q table");
  const int act = a.act_greedy(x.data());
  check(act >= 0 && act < a.q().num_actions(), "the action is one of the table's");
  const std::string once = a.to_json(source).dump();
  check(cvarl::learn::TabularAgent::from_json(json::parse(once), source).to_json(source).dump() ==
            once,
        "round trip");
}

void modular(const json& j, const std::string& source) {
  const auto a = cvarl::learn::ModularAgent::from_json(j, source);
  const std::vector<double> x(static_cast<std::size_t>(a.min_state_dim()), 0.0);
  const int act = a.act_greedy(x.data());
  check(act >= 0 && act < a.num_actions(), "the action is one of the agent's");
  const int area = a.area(x.data());
  check(area == cvarl::learn::kRelearnArea || (area >= 0 && area < a.num_modules()),
        "the area is a module or the re-learning area");
  const std::string once = a.to_json(source).dump();
  check(cvarl::learn::ModularAgent::from_json(json::parse(once), source).to_json(source).dump() ==
            once,
        "round trip");
}

void quantiser(const json& j, const std::string& source) {
  const auto qz = cvarl::learn::Quantiser::from_json(j, source);
  const std::vector<double> x(static_cast<std::size_t>(qz.input_dim()), 0.0);
  const int c = qz.cell(x.data());
  check(c >= 0 && c < qz.num_cells(), "the cell is in range");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "fuzz_agent.json";
  auto parse = [&] {
    const json j = cvarl::parse_json(cvarl::fuzz::text(data, size), source);
    const std::string format = j.is_object() && j.contains("format") && j["format"].is_string()
                                   ? j["format"].get<std::string>()
                                   : "";
    if (format == "cvarl.modular_agent") {
      modular(j, source);
    } else if (format == "cvarl.quantiser") {
      quantiser(j, source);
    } else {
      tabular(j, source);  // and every other format: its error path
    }
  };
  return cvarl::fuzz::run(source, parse);
}
