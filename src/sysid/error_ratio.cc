#include "cvarl/sysid/error_ratio.h"

#include <algorithm>
#include <string>

#include "cvarl/core/error.h"

namespace cvarl::sysid {

namespace {

double ratio(double num, double den) { return den > 0 ? num / den : 0.0; }

}  // namespace

ErrorRatios error_ratios(const PredictionErrors& own, const PredictionErrors& other) {
  if (own.one_step_mse.size() != other.one_step_mse.size()) {
    throw InputError("error ratios: " + std::to_string(own.one_step_mse.size()) +
                     " outputs against " + std::to_string(other.one_step_mse.size()));
  }
  ErrorRatios r;
  r.total_ratio = ratio(other.one_step_total, own.one_step_total);
  r.free_run_ratio = ratio(other.free_run_total, own.free_run_total);
  double sum = 0;
  for (size_t j = 0; j < own.one_step_mse.size(); ++j) {
    if (!(own.one_step_mse[j] > 0)) continue;
    const double q = other.one_step_mse[j] / own.one_step_mse[j];
    sum += q;
    r.max_ratio = std::max(r.max_ratio, q);
    ++r.outputs;
  }
  r.normalised_ratio = r.outputs > 0 ? sum / r.outputs : 0.0;
  return r;
}

}  // namespace cvarl::sysid
