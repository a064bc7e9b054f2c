// Swap-check ratios: the total ratio hides an output that is badly
// predicted when other outputs dominate the total; the normalised and the
// maximum per-output ratio show it.
#include "cvarl/sysid/error_ratio.h"

#include <gtest/gtest.h>

#include "cvarl/core/error.h"

namespace cvarl::sysid {
namespace {

PredictionErrors errors(std::vector<double> one_step, double free_run_total) {
  PredictionErrors e;
  e.one_step_mse = std::move(one_step);
  double s = 0;
  for (double v : e.one_step_mse) s += v;
  e.one_step_total = s / static_cast<double>(e.one_step_mse.size());
  e.free_run_total = free_run_total;
  return e;
}

TEST(ErrorRatios, NormalisedRatioShowsWhatTheTotalHides) {
  // Output 0 is hard for both (MSE 1.0); output 1 is 3x worse under the
  // other model but tiny (0.01 -> 0.03).
  const PredictionErrors own = errors({1.0, 0.01}, 2.0);
  const PredictionErrors other = errors({1.0, 0.03}, 5.0);
  const ErrorRatios r = error_ratios(own, other);
  EXPECT_DOUBLE_EQ(r.total_ratio, 1.03 / 1.01);  // looks like "no difference"
  EXPECT_DOUBLE_EQ(r.normalised_ratio, (1.0 + 3.0) / 2.0);
  EXPECT_DOUBLE_EQ(r.max_ratio, 3.0);
  EXPECT_DOUBLE_EQ(r.free_run_ratio, 2.5);
  EXPECT_EQ(r.outputs, 2);
}

TEST(ErrorRatios, ConstantOutputsAreLeftOutAndNothingToDivideByIsZero) {
  const ErrorRatios r = error_ratios(errors({0.0, 0.5}, 0.0), errors({0.2, 1.0}, 1.0));
  EXPECT_EQ(r.outputs, 1);
  EXPECT_DOUBLE_EQ(r.normalised_ratio, 2.0);
  EXPECT_DOUBLE_EQ(r.max_ratio, 2.0);
  EXPECT_EQ(r.free_run_ratio, 0.0);
  const ErrorRatios none = error_ratios(errors({0.0}, 0.0), errors({1.0}, 1.0));
  EXPECT_EQ(none.outputs, 0);
  EXPECT_EQ(none.normalised_ratio, 0.0);
  EXPECT_EQ(none.total_ratio, 0.0);
}

TEST(ErrorRatios, DifferentOutputCountsAreAnInputError) {
  EXPECT_THROW(error_ratios(errors({1.0}, 1.0), errors({1.0, 2.0}, 1.0)), InputError);
}

}  // namespace
}  // namespace cvarl::sysid
