#include "cvarl/learn/eligibility_traces.h"

#include <algorithm>
#include <cmath>

#include "cvarl/core/error.h"

namespace cvarl::learn {

EligibilityTraces::EligibilityTraces(double lambda) : lambda_(lambda) {
  if (!(lambda >= 0.0 && lambda <= 1.0)) {
    throw InputError("eligibility traces: key 'lambda': must be in [0, 1]");
  }
}

void EligibilityTraces::propagate(QTable& q, const QLearner& learner, int s, int a, double delta,
                                  double decay) {
  if (lambda_ == 0.0) return;
  bool found = false;
  for (Trace& t : traces_) {
    if (t.s == s && t.a == a) {
      t.w = 1.0;  // replacing trace; (s, a) itself was updated by the learner
      found = true;
      continue;
    }
    q.value(t.s, t.a) += learner.next_alpha(t.s, t.a) * delta * t.w;
  }
  if (!found) traces_.push_back({s, a, 1.0});
  for (Trace& t : traces_) t.w *= decay;
  traces_.erase(
      std::remove_if(traces_.begin(), traces_.end(), [](const Trace& t) { return t.w < kCutoff; }),
      traces_.end());
}

}  // namespace cvarl::learn
