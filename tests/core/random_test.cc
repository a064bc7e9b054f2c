// The hand-written random maps of core/random.h: the polar method's pairs
// are standard normal and independent, within bounds set by the sample
// size, and a seed fixes them.
#include "cvarl/core/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cvarl {
namespace {

TEST(NormalPair, MomentsMatchAStandardNormal) {
  Rng rng(123);
  constexpr int kPairs = 200000;
  double sum[2] = {0, 0}, sq[2] = {0, 0}, quart[2] = {0, 0}, cross = 0;
  int beyond2 = 0;
  for (int k = 0; k < kPairs; ++k) {
    const NormalPair z = normal_pair(rng);
    const double v[2] = {z.a, z.b};
    for (int i = 0; i < 2; ++i) {
      sum[i] += v[i];
      sq[i] += v[i] * v[i];
      quart[i] += v[i] * v[i] * v[i] * v[i];
      beyond2 += std::abs(v[i]) > 2.0 ? 1 : 0;
    }
    cross += z.a * z.b;
  }
  const double n = kPairs;
  // Standard errors: mean 1/sqrt(n), variance sqrt(2/n), E z^4 sqrt(96/n),
  // E ab 1/sqrt(n); every bound is 5 of them.
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(sum[i] / n, 0.0, 5.0 / std::sqrt(n));
    EXPECT_NEAR(sq[i] / n, 1.0, 5.0 * std::sqrt(2.0 / n));
    EXPECT_NEAR(quart[i] / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  }
  EXPECT_NEAR(cross / n, 0.0, 5.0 / std::sqrt(n));
  // P(|z| > 2) = 0.0455; binomial standard error over 2n draws.
  const double p = 0.04550026;
  EXPECT_NEAR(beyond2 / (2 * n), p, 5.0 * std::sqrt(p * (1 - p) / (2 * n)));
}

TEST(NormalPair, SameSeedSameDrawsOtherSeedOthers) {
  Rng a(7), b(7), c(8);
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const NormalPair x = normal_pair(a), y = normal_pair(b), z = normal_pair(c);
    ASSERT_EQ(x.a, y.a);
    ASSERT_EQ(x.b, y.b);
    differs = differs || x.a != z.a;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace cvarl
