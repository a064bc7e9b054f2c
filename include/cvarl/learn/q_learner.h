// QLearner: one-step Q-learning, exactly the paper's equation (3),
//
//   Q_{t+1}(x, u) = (1 - alpha_t) Q_t(x, u) + alpha_t (r + gamma max_u' Q_t(x', u')),
//
// with a learning-rate schedule alpha_t (schedule.h) and a fixed discount
// gamma in [0, 1].
//
// How the step ended decides the target:
//   StepEnd::kContinue   the episode goes on from x'        -> bootstrap
//   StepEnd::kTruncated  the step limit cut the episode; x' is a real state
//                        whose future we did not see        -> bootstrap
//   StepEnd::kTerminated a goal / pass / ball out ended the task; there is
//                        no future                          -> target r
//
// A training loop (one robot, one table):
//
//   cvarl::learn::QTable q(quantiser.num_cells());
//   cvarl::learn::QLearnerOptions opts;            // gamma = 0.9 by default
//   cvarl::learn::QLearner learner(q.num_states(), q.num_actions(), opts);
//   int s = quantiser.cell(x);
//   for (;;) {
//     int a = explorer.choose(q, s, rng);
//     ... step the world, get x', r, terminated, truncated ...
//     int s2 = quantiser.cell(x2);
//     learner.update(q, s, a, r, s2, end_of(terminated, truncated));
//     if (terminated || truncated) break;
//     s = s2;
//   }
//   explorer.end_episode();
//
// The learner owns the per-(s, a) visit counts the schedule needs; the
// table is passed in, so a learner can also drive a table it does not own.
// update() does not allocate.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cvarl/learn/q_table.h"
#include "cvarl/learn/schedule.h"

namespace cvarl::learn {

enum class StepEnd { kContinue, kTruncated, kTerminated };

// kTerminated when terminated, else kTruncated when truncated, else kContinue.
inline StepEnd end_of(bool terminated, bool truncated) {
  return terminated ? StepEnd::kTerminated : truncated ? StepEnd::kTruncated : StepEnd::kContinue;
}

// Equation (3) with an explicit alpha: `bootstrap_value` is
// max_u' Q_t(x', u') (ignored when `terminal`). Returns the new Q(s, a).
inline double q_update(QTable& q, int s, int a, double r, double bootstrap_value, bool terminal,
                       double alpha, double gamma) {
  double target = terminal ? r : r + gamma * bootstrap_value;
  double& v = q.value(s, a);
  v = (1.0 - alpha) * v + alpha * target;
  return v;
}

// The message of the RunError that QLearner::update and
// ModularAgent::update_relearn throw instead of writing a target that is
// not finite (NaN or infinity) into a table.
std::string non_finite_target(long long s, int a, double r, double bootstrap_value);

struct QLearnerOptions {
  double gamma = 0.9;  // fixed discount, in [0, 1]
  LearningRateSchedule alpha;

  void validate(const std::string& where) const;
  nlohmann::json to_json() const;
  static QLearnerOptions from_json(const nlohmann::json& j, const std::string& where);
};

class QLearner {
 public:
  QLearner() = default;
  QLearner(int num_states, int num_actions, QLearnerOptions options = {});

  // One update of q(s, a) from reward r and next state s_next (ignored when
  // end == kTerminated; pass any valid index, e.g. s). Returns the temporal-
  // difference error target - Q_t(s, a) before the update.
  //
  // `steps` > 1 is the semi-Markov form used when an action is held until
  // the state changes: r is the discounted reward of the `steps` steps and
  // the bootstrap is discounted by gamma^steps. steps = 1 is equation (3).
  double update(QTable& q, int s, int a, double r, int s_next, StepEnd end, int steps = 1);

  // As update() but with the bootstrap value max_u' Q(x', u') supplied by
  // the caller (used by modular re-learning, whose next state may lie in a
  // no-more-learning area).
  double update_with_bootstrap(QTable& q, int s, int a, double r, double bootstrap_value,
                               StepEnd end, int steps = 1);

  // The alpha the next update of (s, a) will use.
  double next_alpha(int s, int a) const;

  std::uint32_t visits(int s, int a) const { return visits_[index(s, a)]; }
  // Number of updates of (s, *): 0 means state s was never learned.
  std::uint32_t state_visits(int s) const;
  std::int64_t num_updates() const { return num_updates_; }
  const QLearnerOptions& options() const { return options_; }
  int num_states() const { return num_states_; }
  int num_actions() const { return num_actions_; }

  // Forgets the visit counts (e.g. before re-learning in a new environment,
  // so alpha starts high again), keeping the table's values.
  void reset_visits();
  // Raises every visit count below n to n (the learning rate continues
  // from where a schedule reaches after n updates).
  void raise_visits(std::uint32_t n);

  // {"options": {...}, "num_states": N, "num_actions": A,
  //  "num_updates": t, "visits": [[n(0,0), ...], ...]}
  nlohmann::json to_json() const;
  static QLearner from_json(const nlohmann::json& j, const std::string& where);

 private:
  size_t index(int s, int a) const {
    return static_cast<size_t>(s) * static_cast<size_t>(num_actions_) + static_cast<size_t>(a);
  }

  QLearnerOptions options_;
  AlphaTable alpha_;  // options_.alpha, looked up
  int num_states_ = 0;
  int num_actions_ = 0;
  std::int64_t num_updates_ = 0;
  std::vector<std::uint32_t> visits_;
};

}  // namespace cvarl::learn
