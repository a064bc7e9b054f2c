// EligibilityTraces: the backward view of Q(lambda) (Watkins 1989; Sutton and
// Barto 2018, Sec. 12.10) on a QTable, for semi-Markov decisions.
//
// Equation (3) updates only the pair (s, a) just left. With traces, every
// earlier decision of the same trial also moves by its share of the TD error,
//
//   Q(s_j, a_j) += alpha(s_j, a_j) * delta_i * (gamma lambda)^(t_i - t_j),
//
// where t counts control steps (a decision held k steps ages the traces by
// (gamma lambda)^k). A reward then reaches the decisions that led to it in
// one trial instead of one step back per trial, and a state that hides part
// of the world (aliasing) is valued by what actually followed it rather than
// only by the values of its neighbours (Loch and Singh 1998). Watkins' form:
// the traces are cut whenever the action taken is not the learner's greedy
// one, so a return that follows an exploratory action (or, for a module
// whose table does not choose the robot's actions, any other module's
// choice) is not credited to the decisions before it: the off-policy-correct
// Q(lambda). Replacing traces: a pair taken again has its trace set back to 1.
//
//   EligibilityTraces tr(lambda);
//   double delta = learner.update(q, s, a, r, s2, end, k);  // equation (3) on (s, a)
//   tr.propagate(q, learner, s, a, delta, std::pow(gamma * lambda, k), greedy);
//   (greedy: a was argmax Q(s, .) before the update)
//   ... at the end of a trial: tr.clear();
//
// lambda = 0 leaves equation (3) exactly as it is (propagate() only records).
#pragma once

#include <cstdint>
#include <vector>

#include "cvarl/learn/q_learner.h"
#include "cvarl/learn/q_table.h"

namespace cvarl::learn {

class EligibilityTraces {
 public:
  // Traces below this weight are dropped.
  static constexpr double kCutoff = 1e-3;

  explicit EligibilityTraces(double lambda = 0.0);

  double lambda() const { return lambda_; }
  // After `learner` updated (s, a) with TD error `delta`: moves every other
  // traced pair by alpha * delta * weight (alpha as the learner's schedule
  // gives it for that pair; its visit count is not changed), then records
  // (s, a) with weight 1 and multiplies every weight by `decay`
  // ((gamma lambda)^k for a decision held k steps). When `greedy` is false
  // every earlier trace is dropped first, so only (s, a) remains.
  void propagate(QTable& q, const QLearner& learner, int s, int a, double delta, double decay,
                 bool greedy = true);
  // The same over any table: `nudge(s, a, w)` moves the value of the traced
  // pair (s, a) by its learning rate x delta x w (ModularAgent's sparse
  // re-learning rows use it with combined-state indices).
  template <class Nudge>
  void propagate_with(std::int64_t s, int a, double decay, bool greedy, Nudge&& nudge) {
    if (lambda_ == 0.0) return;
    if (!greedy) traces_.clear();
    bool found = false;
    for (Trace& t : traces_) {
      if (t.s == s && t.a == a) {
        t.w = 1.0;  // replacing trace; (s, a) itself was updated by the learner
        found = true;
        continue;
      }
      nudge(t.s, t.a, t.w);
    }
    if (!found) traces_.push_back({s, a, 1.0});
    decay_and_drop(decay);
  }
  // Forgets every trace (the end of a trial).
  void clear() { traces_.clear(); }
  int size() const { return static_cast<int>(traces_.size()); }

 private:
  void decay_and_drop(double decay);

  struct Trace {
    std::int64_t s = 0;
    int a = 0;
    double w = 0;
  };
  double lambda_ = 0;
  std::vector<Trace> traces_;
};

}  // namespace cvarl::learn
