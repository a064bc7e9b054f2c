#include "cvarl/learn/explorer.h"

#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/core/random.h"

namespace cvarl::learn {

ExplorerOptions ExplorerOptions::semi_uniform(double p) {
  ExplorerOptions o;
  o.epsilon = {p, p, 1.0};
  o.epsilon.validate("semi-uniform explorer");
  return o;
}

ExplorerOptions ExplorerOptions::epsilon_greedy(double epsilon0, double epsilon_min, double decay) {
  ExplorerOptions o;
  o.epsilon = {epsilon0, epsilon_min, decay};
  o.epsilon.validate("epsilon-greedy explorer");
  return o;
}

ExplorerOptions ExplorerOptions::greedy() { return semi_uniform(0.0); }

nlohmann::json ExplorerOptions::to_json() const {
  return {{"epsilon", epsilon.to_json()}, {"random_ties", random_ties}};
}

ExplorerOptions ExplorerOptions::from_json(const nlohmann::json& j, const std::string& where) {
  ExplorerOptions o;
  o.epsilon = EpsilonSchedule::from_json(member(j, where, "epsilon"), where + ": epsilon");
  const nlohmann::json& t = member(j, where, "random_ties");
  if (!t.is_boolean()) throw InputError(where + ": key 'random_ties': expected true or false");
  o.random_ties = t.get<bool>();
  return o;
}

Explorer::Explorer(ExplorerOptions options) : options_(options) {
  options_.epsilon.validate("explorer");
}

int Explorer::greedy(const double* q, int n, std::mt19937_64& rng) const {
  int best = 0;
  int ties = 1;
  for (int a = 1; a < n; ++a) {
    if (q[a] > q[best]) {
      best = a;
      ties = 1;
    } else if (q[a] == q[best]) {
      ++ties;
    }
  }
  if (!options_.random_ties || ties == 1) return best;
  int k = uniform_int(rng, ties);
  for (int a = best; a < n; ++a) {
    if (q[a] == q[best] && k-- == 0) return a;
  }
  return best;
}

int Explorer::choose(const double* q, int n, std::mt19937_64& rng, bool* explored) const {
  bool e = uniform01(rng) < current_epsilon_();
  if (explored != nullptr) *explored = e;
  if (e) return uniform_int(rng, n);
  return greedy(q, n, rng);
}

int Explorer::choose(const double* q, int n, std::mt19937_64& rng) const {
  return choose(q, n, rng, nullptr);
}

int Explorer::choose(const QTable& q, int s, std::mt19937_64& rng) const {
  return choose(q.row(s), q.num_actions(), rng, nullptr);
}

}  // namespace cvarl::learn
