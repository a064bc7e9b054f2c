// Identification with default options on systems of the benchmark class
// (class_system: n 2-8, m 1-3, q 1-5, poles 0.45-0.95, one episode of 3000 or
// 20000 samples), judged on a fresh record of the same system (evaluate():
// every sample, the predictor started from its least-squares initial state)
// against the true predictor's own errors on that record (docs/sysid.md, "Systems of the
// benchmark class").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

constexpr int kSystemsPerSet = 12;

struct SetScore {
  int exact = 0;
  double median = 0.0, max = 0.0;
};

SetScore score_set(int set) {
  SetScore score;
  std::vector<double> ratios;
  for (int i = 0; i < kSystemsPerSet; ++i) {
    const std::uint64_t seed = class_seed(set, i);
    const ClassSystem c = class_system(seed);
    const Dataset train = class_training_record(c, seed);
    const SimulatedRecord fresh = class_validation_record(c, seed, 10000);
    const IdentifyResult r = identify(train, IdentifyOptions{});
    const double ratio = evaluate(r.model, fresh.data).one_step_total / fresh.floor(0);
    std::printf("set %d #%2d n=%d m=%d q=%d N=%5ld: l=%2d%s n=%2d, one-step/floor %.4f\n", set, i,
                c.system.n, c.system.m, c.system.q, c.rows, r.model.l,
                r.lag_at_cap ? "(cap)" : "", r.model.n, ratio);
    score.exact += r.model.n == c.system.n;
    ratios.push_back(ratio);
    // The flags say whether the minimum sits on the bound.
    EXPECT_EQ(r.lag_at_cap, r.model.l == r.max_lag);
    EXPECT_EQ(r.order_at_cap, r.model.n == r.max_order);
  }
  std::sort(ratios.begin(), ratios.end());
  score.median = 0.5 * (ratios[kSystemsPerSet / 2 - 1] + ratios[kSystemsPerSet / 2]);
  score.max = ratios.back();
  return score;
}

TEST(ClassSystems, OrdersAndOneStepErrorsOnFourSets) {
  int exact = 0;
  for (int set = 1; set <= 4; ++set) {
    const SetScore s = score_set(set);
    std::printf("set %d: %d/12 orders exact, one-step/floor median %.4f max %.4f\n", set, s.exact,
                s.median, s.max);
    EXPECT_LE(s.median, 1.03) << "set " << set;
    EXPECT_LE(s.max, 1.10) << "set " << set;
    exact += s.exact;
  }
  // 48 systems: at least 90 % of the orders exact.
  EXPECT_GE(exact, 44);
}

TEST(ClassSystems, TheGeneratorIsDeterministicAndInItsClass) {
  for (int i = 0; i < 40; ++i) {
    const ClassSystem a = class_system(class_seed(9, i)), b = class_system(class_seed(9, i));
    EXPECT_EQ(a.system.A, b.system.A);
    EXPECT_EQ(a.rows, b.rows);
    const Model& s = a.system;
    EXPECT_GE(s.n, 2);
    EXPECT_LE(s.n, 8);
    EXPECT_GE(s.m, 1);
    EXPECT_LE(s.m, 3);
    EXPECT_GE(s.q, 1);
    EXPECT_LE(s.q, 5);
    EXPECT_TRUE(a.rows == 3000 || a.rows == 20000);
    const double rho = spectral_radius(s.A);
    EXPECT_GE(rho, 0.45 - 1e-9);
    EXPECT_LE(rho, 0.95 + 1e-9);
    EXPECT_LT(spectral_radius(s.A - s.K * s.C), 1.0);
  }
}

}  // namespace
}  // namespace cvarl::sysid
