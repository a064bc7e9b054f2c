// Degenerate data: clear InputErrors, or a documented regularised result.
#include <gtest/gtest.h>

#include "cvarl/core/error.h"
#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

Dataset sample(int episodes = 2, long rows = 1500) {
  return simulate(random_system(3, 2, 2, 61), episodes, rows, 62);
}

bool finite(const Model& m) {
  return m.A.allFinite() && m.B.allFinite() && m.C.allFinite() && m.D.allFinite() &&
         m.K.allFinite() && m.R.allFinite() && m.state_map.allFinite();
}

void expect_error_mentioning(const Dataset& d, const IdentifyOptions& o, const std::string& word) {
  try {
    identify(d, o);
    ADD_FAILURE() << "no error; expected one mentioning " << word;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(BadData, ConstantChannelNamesTheChannel) {
  Dataset d = sample();
  for (auto& e : d.episodes) e.y.col(1).setConstant(3.5);
  expect_error_mentioning(d, {}, "'y2' is constant");
}

TEST(BadData, TooFewRowsForTheLag) {
  IdentifyOptions o;
  o.max_lag = 10;
  expect_error_mentioning(sample(1, 60), o, "too few samples for max lag 10");
  o.max_lag = 2;
  EXPECT_NO_THROW(identify(sample(1, 60), o));
  // The automatic max lag is the largest the data support: 60 rows of
  // d = 4 channels give 60 - 2L + 1 >= 16 L + 1 windows for L <= 3.
  EXPECT_EQ(automatic_max_lag(sample(1, 60)), 3);
  EXPECT_EQ(identify(sample(1, 60), {}).max_lag, 3);
  o.max_lag = -1;
  expect_error_mentioning(sample(1, 10), o, "too few samples");
}

TEST(BadData, NonFiniteValuesAndBadOptions) {
  Dataset d = sample();
  d.episodes[1].u(7, 0) = std::numeric_limits<double>::quiet_NaN();
  expect_error_mentioning(d, {}, "NaN");
  IdentifyOptions o;
  o.min_lag = 0;
  expect_error_mentioning(sample(), o, "min lag");
  o = {};
  o.max_order = 0;
  expect_error_mentioning(sample(), o, "max order");
}

TEST(BadData, DuplicatedInputGivesAFiniteRegularisedModelOfTheSameOrder) {
  const Dataset d = sample();
  Dataset dup = d;
  dup.input_names.push_back("u1_copy");
  for (auto& e : dup.episodes) {
    e.u.conservativeResize(Eigen::NoChange, 3);
    e.u.col(2) = e.u.col(0);
  }
  const IdentifyResult a = identify(d, {});
  const IdentifyResult b = identify(dup, {});
  EXPECT_TRUE(finite(b.model));
  EXPECT_EQ(a.model.n, b.model.n);
  // The fit is the same: the copy adds no information.
  EXPECT_NEAR(a.model.log_det_R, b.model.log_det_R, 1e-3);
  const PredictionErrors ea = evaluate(a.model, d), eb = evaluate(b.model, dup);
  EXPECT_NEAR(eb.one_step_total / ea.one_step_total, 1.0, 1e-3);
}

TEST(Determinism, SameDataSameModelBitForBit) {
  const IdentifyResult a = identify(sample(), {});
  const IdentifyResult b = identify(sample(), {});
  EXPECT_EQ(model_to_json(a.model).dump(), model_to_json(b.model).dump());
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i)
    EXPECT_EQ(a.candidates[i].aic, b.candidates[i].aic);
}

TEST(Aic, FormulaAndSmallSampleCorrection) {
  // n=2, m=1, q=2: M = 2*5 + 2 + 3 = 15; f = 100 / (100 - (7.5 + 1.5)) = 100/91.
  EXPECT_DOUBLE_EQ(aic_value(-1.0, 2, 1, 2, 100), -100.0 + 2.0 * (100.0 / 91.0) * 15.0);
  EXPECT_TRUE(std::isinf(aic_value(0.0, 2, 1, 2, 9)));
}

}  // namespace
}  // namespace cvarl::sysid
