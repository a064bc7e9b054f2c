// How much worse one model predicts a dataset than another (the paper's
// swap check: a robot's data under the other robot's model, over its own).
//
// The one-step total (mean of the per-output MSEs) is dominated by the
// outputs no model predicts well, so it hides a model that is wrong on a
// few outputs (docs/real.md, "The swap check"); the normalised ratio weighs
// every output alike:
//
//   total_ratio      = other.one_step_total / own.one_step_total
//   normalised_ratio = mean_j other.one_step_mse[j] / own.one_step_mse[j]
//   max_ratio        = max_j  other.one_step_mse[j] / own.one_step_mse[j]
//   free_run_ratio   = other.free_run_total / own.free_run_total
//
// Outputs whose own MSE is 0 (constant in the data) are left out of the
// per-output ratios; a ratio with nothing to divide by is 0.
#pragma once

#include "cvarl/sysid/estimator.h"

namespace cvarl::sysid {

struct ErrorRatios {
  double total_ratio = 0;
  double normalised_ratio = 0;
  double max_ratio = 0;
  double free_run_ratio = 0;
  int outputs = 0;  // outputs in the per-output ratios
};

// Throws InputError when the two have different output counts.
ErrorRatios error_ratios(const PredictionErrors& own, const PredictionErrors& other);

}  // namespace cvarl::sysid
