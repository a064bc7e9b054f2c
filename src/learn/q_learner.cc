#include "cvarl/learn/q_learner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"

namespace cvarl::learn {

std::string non_finite_target(long long s, int a, double r, double bootstrap_value) {
  std::ostringstream m;
  m << "Q-learning update of Q(" << s << ", " << a << "): reward " << r << " and bootstrap value "
    << bootstrap_value
    << " give a target that is not finite; refusing to write it into the Q table";
  return m.str();
}

void QLearnerOptions::validate(const std::string& where) const {
  if (!(gamma >= 0.0 && gamma <= 1.0)) {
    throw InputError(where + ": key 'gamma': must be in [0, 1]");
  }
  alpha.validate(where);
}

nlohmann::json QLearnerOptions::to_json() const {
  return {{"gamma", gamma}, {"alpha", alpha.to_json()}};
}

QLearnerOptions QLearnerOptions::from_json(const nlohmann::json& j, const std::string& where) {
  QLearnerOptions o;
  o.gamma = finite_number(member(j, where, "gamma"), where, "gamma");
  o.alpha = LearningRateSchedule::from_json(member(j, where, "alpha"), where + ": alpha");
  o.validate(where);
  return o;
}

QLearner::QLearner(int num_states, int num_actions, QLearnerOptions options)
    : options_(options), num_states_(num_states), num_actions_(num_actions) {
  if (num_states <= 0 || num_actions <= 0) {
    throw InputError("Q learner: num_states and num_actions must be positive");
  }
  options_.validate("Q learner options");
  alpha_ = AlphaTable(options_.alpha);
  visits_.assign(static_cast<size_t>(num_states) * static_cast<size_t>(num_actions), 0);
}

double QLearner::next_alpha(int s, int a) const {
  return alpha_(visits_[index(s, a)], num_updates_);
}

double QLearner::update(QTable& q, int s, int a, double r, int s_next, StepEnd end, int steps) {
  double boot = end == StepEnd::kTerminated ? 0.0 : q.max_value(s_next);
  return update_with_bootstrap(q, s, a, r, boot, end, steps);
}

double QLearner::update_with_bootstrap(QTable& q, int s, int a, double r, double bootstrap_value,
                                       StepEnd end, int steps) {
  bool terminal = end == StepEnd::kTerminated;
  double before = q.value(s, a);
  const double discount = steps == 1 ? options_.gamma : std::pow(options_.gamma, steps);
  double target = terminal ? r : r + discount * bootstrap_value;
  // No NaN or infinity ever reaches a Q table: checked here, at save and at load.
  if (!std::isfinite(target)) throw RunError(non_finite_target(s, a, r, bootstrap_value));
  q_update(q, s, a, r, bootstrap_value, terminal, next_alpha(s, a), discount);
  std::uint32_t& n = visits_[index(s, a)];
  if (n < std::numeric_limits<std::uint32_t>::max()) ++n;
  ++num_updates_;
  return target - before;
}

std::uint32_t QLearner::state_visits(int s) const {
  std::uint64_t sum = 0;
  for (int a = 0; a < num_actions_; ++a) sum += visits_[index(s, a)];
  return sum > std::numeric_limits<std::uint32_t>::max() ? std::numeric_limits<std::uint32_t>::max()
                                                         : static_cast<std::uint32_t>(sum);
}

void QLearner::raise_visits(std::uint32_t n) {
  for (auto& v : visits_) v = std::max(v, n);
}

void QLearner::reset_visits() {
  std::fill(visits_.begin(), visits_.end(), 0);
  num_updates_ = 0;
}

nlohmann::json QLearner::to_json() const {
  nlohmann::json rows = nlohmann::json::array();
  for (int s = 0; s < num_states_; ++s) {
    nlohmann::json r = nlohmann::json::array();
    for (int a = 0; a < num_actions_; ++a) r.push_back(visits_[index(s, a)]);
    rows.push_back(std::move(r));
  }
  return {{"options", options_.to_json()},
          {"num_states", num_states_},
          {"num_actions", num_actions_},
          {"num_updates", num_updates_},
          {"visits", std::move(rows)}};
}

QLearner QLearner::from_json(const nlohmann::json& j, const std::string& where) {
  QLearnerOptions o = QLearnerOptions::from_json(member(j, where, "options"), where + ": options");
  int ns = static_cast<int>(integer_in(member(j, where, "num_states"), where, "num_states", 1,
                                       std::numeric_limits<int>::max()));
  int na = static_cast<int>(
      integer_in(member(j, where, "num_actions"), where, "num_actions", 1, 1 << 16));
  long long updates = integer_in(member(j, where, "num_updates"), where, "num_updates", 0,
                                 std::numeric_limits<long long>::max());
  // The rows are read before the counts are allocated, so that the sizes
  // cannot claim more memory than the file holds (num_states 2^31 - 1 with
  // no rows was a std::bad_alloc).
  const nlohmann::json& rows = member(j, where, "visits");
  if (!rows.is_array() || rows.size() != static_cast<size_t>(ns)) {
    throw InputError(where + ": key 'visits': expected " + std::to_string(ns) + " rows");
  }
  std::vector<std::vector<int>> counts;
  counts.reserve(static_cast<size_t>(ns));
  for (int s = 0; s < ns; ++s) {
    std::string key = "visits[" + std::to_string(s) + "]";
    counts.push_back(
        int_vector(rows[static_cast<size_t>(s)], where, key, 0, std::numeric_limits<int>::max()));
    if (counts.back().size() != static_cast<size_t>(na)) {
      throw InputError(where + ": key '" + key + "': expected " + std::to_string(na) + " counts");
    }
  }
  QLearner l(ns, na, o);
  l.num_updates_ = updates;
  for (int s = 0; s < ns; ++s) {
    for (int a = 0; a < na; ++a) {
      l.visits_[l.index(s, a)] = static_cast<std::uint32_t>(counts[static_cast<size_t>(s)][a]);
    }
  }
  return l;
}

}  // namespace cvarl::learn
