#include "cvarl/learn/eligibility_traces.h"

#include <algorithm>
#include <cmath>

#include "cvarl/core/error.h"

namespace cvarl::learn {

EligibilityTraces::EligibilityTraces(double lambda, Kind kind) : lambda_(lambda), kind_(kind) {
  if (!(lambda >= 0.0 && lambda <= 1.0)) {
    throw InputError("eligibility traces: key 'lambda': must be in [0, 1]");
  }
}

void EligibilityTraces::propagate(QTable& q, const QLearner& learner, int s, int a, double delta,
                                  double decay, bool greedy) {
  if (lambda_ == 0.0) return;
  if (kind_ == Kind::kWatkins && !greedy) traces_.clear();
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

EligibilityTraces::Kind trace_kind(const std::string& name, const std::string& where) {
  if (name == "naive") return EligibilityTraces::Kind::kNaive;
  if (name == "watkins") return EligibilityTraces::Kind::kWatkins;
  throw InputError(where + ": key 'traces': expected \"naive\" or \"watkins\"");
}

const char* trace_kind_name(EligibilityTraces::Kind kind) {
  return kind == EligibilityTraces::Kind::kWatkins ? "watkins" : "naive";
}

}  // namespace cvarl::learn
