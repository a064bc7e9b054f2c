#include "cvarl/learn/module.h"

#include <algorithm>
#include <limits>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/learn/json_util.h"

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

void Module::nudge(int cell, int a, double amount) {
  if (share == 0.0 || shared_axes.empty()) {
    q.value(cell, a) += amount;
    return;
  }
  for_each_sibling(cell, [&](int c) { q.value(c, a) += c == cell ? amount : share * amount; });
}

std::vector<int> Module::siblings(int cell) const {
  std::vector<int> out;
  for_each_sibling(cell, [&](int c) { out.push_back(c); });
  return out;
}

void Module::check_sharing(const std::string& where) const {
  if (!(share >= 0.0 && share <= 1.0)) {
    throw InputError(where + ": key 'share': expected a number in [0, 1]");
  }
  if (shared_axes.empty()) return;
  if (quantiser.method() == QuantiserOptions::Method::kKMeans) {
    throw InputError(where + ": key 'shared_axes': a k-means quantiser has no axes to share over");
  }
  if (shared_axes.size() > 16) throw InputError(where + ": key 'shared_axes': more than 16 axes");
  std::vector<int> seen;
  for (int ax : shared_axes) {
    if (ax < 0 || ax >= quantiser.input_dim()) {
      throw InputError(where + ": key 'shared_axes': axis " + std::to_string(ax) + " outside [0, " +
                       std::to_string(quantiser.input_dim()) + ")");
    }
    if (std::find(seen.begin(), seen.end(), ax) != seen.end()) {
      throw InputError(where + ": key 'shared_axes': axis " + std::to_string(ax) + " twice");
    }
    seen.push_back(ax);
  }
}

int Module::max_dim() const {
  return dims.empty() ? -1 : *std::max_element(dims.begin(), dims.end());
}

nlohmann::json Module::to_json(const std::string& where) const {
  const std::string w = where + ": module '" + printable(name) + "'";
  nlohmann::json j = {{"name", name},
                      {"dims", dims},
                      {"quantiser", quantiser.to_json(w + ": quantiser")},
                      {"q_table", q.to_json(w + ": q_table")},
                      {"learner", learner.to_json()}};
  if (share > 0.0) {
    j["share"] = share;
    j["shared_axes"] = shared_axes;
  }
  return j;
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
  if (j.contains("share")) {
    m.share = finite_number(member(j, w, "share"), w, "share");
    m.shared_axes = int_vector(member(j, w, "shared_axes"), w, "shared_axes", 0,
                               std::numeric_limits<int>::max());
    m.check_sharing(w);
  }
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
