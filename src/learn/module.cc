#include "cvarl/learn/module.h"

#include <algorithm>
#include <limits>

#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/core/printable.h"

namespace cvarl::learn {

namespace {

// `where` names the module ("<file>: modules[0]: module 'avoid'" when read
// from a file).
void check_dims(const std::vector<int>& dims, const Quantiser& quantiser,
                const std::string& where) {
  if (static_cast<int>(dims.size()) != quantiser.input_dim()) {
    throw InputError(where + ": key 'dims': " + std::to_string(dims.size()) +
                     " indices but the quantiser reads " + std::to_string(quantiser.input_dim()) +
                     " dimensions");
  }
  for (int d : dims) {
    if (d < 0) throw InputError(where + ": key 'dims': negative index");
  }
}

}  // namespace

Module Module::make(std::string name, std::vector<int> dims, Quantiser quantiser,
                    QLearnerOptions options, int num_actions) {
  check_dims(dims, quantiser, "module '" + printable(name) + "'");
  Module m;
  m.name = std::move(name);
  m.dims = std::move(dims);
  m.q = QTable(quantiser.num_cells(), num_actions);
  m.learner = QLearner(quantiser.num_cells(), num_actions, options);
  m.quantiser = std::move(quantiser);
  return m;
}

int Module::max_dim() const {
  return dims.empty() ? -1 : *std::max_element(dims.begin(), dims.end());
}

nlohmann::json Module::to_json(const std::string& where) const {
  const std::string w = where + ": module '" + printable(name) + "'";
  return {{"name", name},
          {"dims", dims},
          {"quantiser", quantiser.to_json(w + ": quantiser")},
          {"q_table", q.to_json(w + ": q_table")},
          {"learner", learner.to_json()}};
}

Module Module::from_json(const nlohmann::json& j, const std::string& where) {
  std::string name = string_in(member(j, where, "name"), where, "name");
  const std::string w = where + ": module '" + printable(name) + "'";
  std::vector<int> dims =
      int_vector(member(j, w, "dims"), w, "dims", 0, std::numeric_limits<int>::max());
  Quantiser qz = Quantiser::from_json(member(j, w, "quantiser"), w + ": quantiser");
  QTable q = QTable::from_json(member(j, w, "q_table"), w + ": q_table");
  QLearner l = QLearner::from_json(member(j, w, "learner"), w + ": learner");
  check_dims(dims, qz, w);  // before make, whose message cannot name the file
  Module m = make(name, dims, std::move(qz), l.options(), q.num_actions());
  if (q.num_states() != m.q.num_states() || l.num_states() != q.num_states() ||
      l.num_actions() != q.num_actions()) {
    throw InputError(w + ": key 'q_table': " + std::to_string(q.num_states()) +
                     " states but the quantiser has " + std::to_string(m.q.num_states()) +
                     " cells (or the learner disagrees)");
  }
  m.q = std::move(q);
  m.learner = std::move(l);
  return m;
}

Eigen::MatrixXd gather_columns(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                               const std::vector<int>& dims) {
  Eigen::MatrixXd out(samples.rows(), static_cast<Eigen::Index>(dims.size()));
  for (size_t j = 0; j < dims.size(); ++j) {
    if (dims[j] < 0 || dims[j] >= samples.cols()) {
      throw InputError("gather_columns: index " + std::to_string(dims[j]) + " outside [0, " +
                       std::to_string(samples.cols()) + ")");
    }
    out.col(static_cast<Eigen::Index>(j)) = samples.col(dims[j]);
  }
  return out;
}

}  // namespace cvarl::learn
