// AlphaTable (learn/schedule.h): the looked-up learning rate is exactly the
// schedule's formula, for every visit count, with or without a floor.
#include <gtest/gtest.h>

#include <cstdint>

#include "cvarl/learn/schedule.h"

namespace cvarl::learn {
namespace {

void expect_same_everywhere(const LearningRateSchedule& s) {
  const AlphaTable table(s);
  for (std::uint32_t n = 0; n < 300000; ++n) {
    const std::int64_t t = 7 * static_cast<std::int64_t>(n);
    ASSERT_EQ(table(n, t), s.alpha(n, t)) << "n " << n;
  }
  for (std::uint32_t n : {1000000u, 123456789u, 4294967295u})
    ASSERT_EQ(table(n, 0), s.alpha(n, 0)) << "n " << n;
}

TEST(LearningRateTable, LookupEqualsTheFormula) {
  LearningRateSchedule s;  // visit count, exponent 0.8, floor 0.02
  expect_same_everywhere(s);
  s.exponent = 0.6;  // paper.toml
  s.alpha_min = 0.05;
  expect_same_everywhere(s);
  s.alpha0 = 0.5;
  s.exponent = 1.0;
  s.alpha_min = 0.0;  // no floor: the running average, computed each time
  expect_same_everywhere(s);
  s.alpha_min = 1e-9;  // a floor only reached far beyond the table
  s.exponent = 0.51;
  expect_same_everywhere(s);
  s.kind = LearningRateSchedule::Kind::kGlobalDecay;  // depends on t: computed
  s.alpha_min = 0.05;
  expect_same_everywhere(s);
  s.kind = LearningRateSchedule::Kind::kConstant;
  expect_same_everywhere(s);
}

}  // namespace
}  // namespace cvarl::learn
