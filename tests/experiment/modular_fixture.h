// Shared helpers of the modular-agent tests (relearn_traces_test.cc,
// module_holds_test.cc): a shooter's state of three targets (ball, goal,
// passer) with one continuous axis each and its visibility entry, and
// sample states to fit its quantisers on.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "cvarl/experiment/state_source.h"

namespace cvarl::experiment::testing {

inline std::vector<Segment> three_targets() {
  return {{"ball", 0, 2, 1}, {"goal", 2, 2, 3}, {"passer", 4, 2, 5}};
}

// 2000 rows: every target's axis uniform in [-1, 1], always in view, so
// with b equal-frequency bins a module's cell is the axis' b-quantile.
inline Eigen::MatrixXd uniform_samples(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd s(2000, 6);
  for (Eigen::Index r = 0; r < s.rows(); ++r) {
    for (int t = 0; t < 3; ++t) {
      s(r, 2 * t) = u(rng);
      s(r, 2 * t + 1) = 1.0;
    }
  }
  return s;
}

}  // namespace cvarl::experiment::testing
