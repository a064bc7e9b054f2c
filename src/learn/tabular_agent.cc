#include "cvarl/learn/tabular_agent.h"

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"

namespace cvarl::learn {

TabularAgent::TabularAgent(Quantiser quantiser, QLearnerOptions options, int num_actions)
    : quantiser_(std::move(quantiser)),
      q_(quantiser_.num_cells(), num_actions),
      learner_(quantiser_.num_cells(), num_actions, options) {}

double TabularAgent::update(const double* x, int a, double r, const double* x_next, StepEnd end,
                            int steps) {
  const int s = state(x);
  const int s2 = end == StepEnd::kTerminated ? s : state(x_next);
  return learner_.update(q_, s, a, r, s2, end, steps);
}

nlohmann::json TabularAgent::to_json(const std::string& where) const {
  return {{"format", "cvarl.tabular_agent"},
          {"version", 1},
          {"quantiser", quantiser_.to_json(where + ": quantiser")},
          {"q_table", q_.to_json(where + ": q_table")},
          {"learner", learner_.to_json()}};
}

TabularAgent TabularAgent::from_json(const nlohmann::json& j, const std::string& where) {
  expect_format(j, where, "cvarl.tabular_agent", 1);
  TabularAgent t;
  t.quantiser_ = Quantiser::from_json(member(j, where, "quantiser"), where + ": quantiser");
  t.q_ = QTable::from_json(member(j, where, "q_table"), where + ": q_table");
  t.learner_ = QLearner::from_json(member(j, where, "learner"), where + ": learner");
  if (t.q_.num_states() != t.quantiser_.num_cells() ||
      t.learner_.num_states() != t.q_.num_states() ||
      t.learner_.num_actions() != t.q_.num_actions()) {
    throw InputError(where + ": key 'q_table': sizes of quantiser, Q table and learner disagree");
  }
  return t;
}

void TabularAgent::save(const std::filesystem::path& path) const {
  write_file_atomic(path, to_json(path.string()).dump() + "\n");
}

TabularAgent TabularAgent::load(const std::filesystem::path& path) {
  const std::string where = path.string();
  return from_json(parse_json(read_text_file(path), where), where);
}

}  // namespace cvarl::learn
