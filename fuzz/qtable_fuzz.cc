// libFuzzer target: the Q-table file (learn/q_table.h). A table that loads
// holds only finite values and round-trips exactly.
#include "cvarl/core/json_reader.h"
#include "cvarl/learn/q_table.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using cvarl::fuzz::check;
  const std::string source = "fuzz.qtable.json";
  auto parse = [&] {
    // QTable::load is exactly this on the file's text.
    const nlohmann::json j = cvarl::parse_json(cvarl::fuzz::text(data, size), source);
    const cvarl::learn::QTable q = cvarl::learn::QTable::from_json(j, source);
    check(q.num_states() > 0 && q.num_actions() > 0, "sizes are positive");
    check(q.all_finite(), "values are finite");
    check(static_cast<long long>(q.values().size()) ==
              static_cast<long long>(q.num_states()) * q.num_actions(),
          "values fill the table");
    check(cvarl::learn::QTable::from_json(q.to_json(source), source) == q, "round trip");
  };
  return cvarl::fuzz::run(source, parse);
}
