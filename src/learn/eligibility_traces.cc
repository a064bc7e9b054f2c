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
                                  double decay, bool greedy) {
  propagate_with(s, a, decay, greedy, [&](std::int64_t ts, int ta, double w) {
    const int si = static_cast<int>(ts);
    q.value(si, ta) += learner.next_alpha(si, ta) * delta * w;
  });
}

void EligibilityTraces::decay_and_drop(double decay) {
  for (Trace& t : traces_) t.w *= decay;
  traces_.erase(
      std::remove_if(traces_.begin(), traces_.end(), [](const Trace& t) { return t.w < kCutoff; }),
      traces_.end());
}

}  // namespace cvarl::learn
