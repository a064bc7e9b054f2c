// ModularLearner: the learning procedure around a ModularAgent (Section 4.2
// of the paper) for any number of modules: the separate module passes, each
// module with its own reward channel, then the coordinated stage, in which
// the re-learning area learns from the summed reward.
//
// It adds to the ModularAgent:
//   - Watkins' Q(lambda) traces (learn/eligibility_traces.h), one set per
//     module for the module passes (all with the same lambda) and one for
//     the re-learning area (its own lambda);
//   - relative margins: at coordinate(), module i's margin becomes
//     margin x mean_spread(i), the margin in units of what module i learned;
//   - modules that keep learning after coordination (keep_modules_learning()).
//
// Rewards: learn() takes one reward per module, module i learning from
// rewards[i]; the re-learning area learns from their sum
// rewards[0] + rewards[1] + ... (in that order).
//
//   ModularLearner l(ModularAgent(std::move(modules), co), lambda, relearn_lambda, relative);
//   for each trial of the module passes:
//     for each decision: a = l.act(x, explorer, rng);   // module 0 alone
//                        ... -> x2, rewards ...; l.learn(x, a, rewards, x2, end, k);
//     l.end_trial();
//   l.coordinate();                                     // then the same loop
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "cvarl/learn/eligibility_traces.h"
#include "cvarl/learn/explorer.h"
#include "cvarl/learn/modular_agent.h"

namespace cvarl::learn {

class ModularLearner {
 public:
  ModularLearner() = default;
  // `lambda`: the module passes' traces, `relearn_lambda`: the re-learning
  // area's (0: plain equation (3)); `margin_relative`: coordinate() sets
  // relative margins. Throws InputError on a lambda outside [0, 1].
  ModularLearner(ModularAgent agent, double lambda, double relearn_lambda,
                 bool margin_relative = false);

  const ModularAgent& agent() const { return agent_; }
  ModularAgent& agent() { return agent_; }
  int num_modules() const { return agent_.num_modules(); }
  bool coordinated() const { return coordinated_; }
  bool margin_relative() const { return margin_relative_; }
  bool modules_learn() const { return modules_learn_; }
  double lambda() const { return lambda_; }
  double relearn_lambda() const { return relearn_traces_.lambda(); }

  // Module 0 alone before coordinate(), the coordinated choice after.
  int act(const double* x, const Explorer& explorer, std::mt19937_64& rng) const;
  // One (semi-Markov) transition x -a-> x_next held `steps` steps, with one
  // reward per module (std::invalid_argument otherwise). Before
  // coordinate(): every module by equation (3) with its own reward, and its
  // traces. After: the re-learning area's update with the summed reward
  // (nothing when x is in a no-more-learning area, whose traces are then
  // cut), then the module passes too when keep_modules_learning() was called.
  void learn(const double* x, int a, std::span<const double> rewards, const double* x_next,
             StepEnd end, int steps);
  // The combined state index of x.
  std::uint64_t key(const double* x) const;
  // The end of a trial: every trace is forgotten.
  void end_trial();
  // From the module passes to the coordinated stage (with relative margins,
  // fixed here from the modules' learned rows).
  void coordinate();
  // The modules go on learning after coordination, their visit counts
  // raised to where their schedule reaches its floor (alpha = 1 would
  // overwrite what they learned).
  void keep_modules_learning();
  // The smallest power-of-two visit count at which `alpha` is at its floor
  // (at most 2^30).
  static std::uint32_t floor_visits(const LearningRateSchedule& alpha);

  // This learner's values carried to `to` (a fresh learner over a new state
  // layout, the same modules in the same order) through paired samples: row
  // t of `old_states` (this learner's layout) and of `new_states` (to's) are
  // the same time step. Module tables go by transfer_values(); each new
  // combined state that samples map from re-learned old states gets the row
  // and visit counts of the old state most of them come from (the lowest
  // index on a tie). `to` also takes the stage, the margins as fixed and the
  // relative-margin flag; its lambdas stay its own.
  void transfer_to(ModularLearner& to, const Eigen::MatrixXd& old_states,
                   const Eigen::MatrixXd& new_states) const;

  // ModularAgent::to_json() with "coordinated", and when set "lambda",
  // "margin_relative", "relearn_lambda", "modules_learn".
  nlohmann::json to_json() const;
  // The inverse; InputError naming `where` and the key on a malformed
  // document.
  static ModularLearner from_json(const nlohmann::json& j, const std::string& where = "agent");
  // "modular: c_0 x c_1 x ... cells, n re-learning states".
  std::string describe() const;

 private:
  void learn_modules(const double* x, int a, std::span<const double> rewards, const double* x_next,
                     StepEnd end, int steps);
  void update_module(int i, const double* x, int a, double reward, const double* x_next,
                     StepEnd end, int steps);
  void relearn(const double* x, int a, double reward, const double* x_next, StepEnd end, int steps);
  void transfer_relearn_rows(const Eigen::MatrixXd& old_states, const Eigen::MatrixXd& new_states,
                             ModularAgent& to) const;

  ModularAgent agent_;
  bool coordinated_ = false;
  bool margin_relative_ = false;
  bool modules_learn_ = false;  // keep_modules_learning() was called
  double lambda_ = 0;
  std::vector<EligibilityTraces> traces_;  // one per module
  EligibilityTraces relearn_traces_;
};

}  // namespace cvarl::learn
