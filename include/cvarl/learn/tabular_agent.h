// TabularAgent: plain Q-learning on one quantised state vector — one
// Quantiser, one QTable, one QLearner. The baselines use it (Q on quantised
// raw image features, window-Q on the last few observations and actions, Q
// on the true relative state), and it is the shape of a single module.
//
//   QLearnerOptions lo;                  // gamma 0.9, visit-count alpha
//   TabularAgent agent(Quantiser::fit(samples, QuantiserOptions{}), lo);
//   Explorer explorer(ExplorerOptions::epsilon_greedy(0.5, 0.05, 0.999));
//   for each trial:
//     for each step:
//       int a = agent.act(x.data(), explorer, rng);
//       ... step -> x2, r, end ...
//       agent.update(x.data(), a, r, x2.data(), end);
//     explorer.end_episode();
//   int a = agent.act_greedy(x.data());   // evaluation
//
// File: {"format": "cvarl.tabular_agent", "version": 1, "quantiser": {...},
//        "q_table": {...}, "learner": {...}}.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "cvarl/learn/explorer.h"
#include "cvarl/learn/q_learner.h"
#include "cvarl/learn/q_table.h"
#include "cvarl/learn/quantiser.h"

namespace cvarl::learn {

class TabularAgent {
 public:
  TabularAgent() = default;
  explicit TabularAgent(Quantiser quantiser, QLearnerOptions options = {},
                        int num_actions = kNumActions);

  // The cell of state x (quantiser().input_dim() values).
  int state(const double* x) const { return quantiser_.cell(x); }
  int act(const double* x, const Explorer& explorer, std::mt19937_64& rng) const {
    return explorer.choose(q_, state(x), rng);
  }
  // Greedy, lowest index on ties.
  int act_greedy(const double* x) const { return q_.best_action(state(x)); }

  // Equation (3) for x -> x_next (x_next ignored when terminated).
  double update(const double* x, int a, double r, const double* x_next, StepEnd end,
                int steps = 1);
  // The same on cells already computed.
  double update_cells(int s, int a, double r, int s_next, StepEnd end) {
    return learner_.update(q_, s, a, r, s_next, end);
  }

  const Quantiser& quantiser() const { return quantiser_; }
  const QTable& q() const { return q_; }
  QTable& q() { return q_; }
  const QLearner& learner() const { return learner_; }
  QLearner& learner() { return learner_; }

  nlohmann::json to_json(const std::string& where = "tabular agent") const;
  static TabularAgent from_json(const nlohmann::json& j,
                                const std::string& where = "tabular agent");
  void save(const std::filesystem::path& path) const;
  static TabularAgent load(const std::filesystem::path& path);

 private:
  Quantiser quantiser_;
  QTable q_;
  QLearner learner_;
};

}  // namespace cvarl::learn
