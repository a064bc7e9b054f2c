// Random stable innovation-form systems of known order and their simulated
// data: the ground truth the identification is tested and benchmarked on.
#pragma once

#include <cstdint>

#include "cvarl/sysid/dataset.h"
#include "cvarl/sysid/model.h"

namespace cvarl::sysid {

struct RandomSystemOptions {
  double min_modulus = 0.5;  // eigenvalue moduli of A are drawn in [min, max]
  double max_modulus = 0.9;
  double noise = 0.2;  // innovation standard deviation (R ~ noise^2)
  double gain = 0.3;   // scale of K
};

// A random (n, m, q) system in innovation form with eigenvalues of moderate
// modulus (real ones and complex pairs), a random orthogonal basis, and a
// well-conditioned innovation covariance R; A - K C is stable. Same seed,
// same system. state_map is left empty; l = 1.
Model random_system(int n, int m, int q, std::uint64_t seed,
                    const RandomSystemOptions& options = {});

// Simulates `episodes` episodes of `rows` samples each, with white Gaussian
// inputs of unit variance around u_mean and innovations e ~ N(0, R), after a
// burn-in of 500 steps so every episode starts stationary. Deterministic in
// `seed`.
Dataset simulate(const Model& system, int episodes, long rows, std::uint64_t seed);

}  // namespace cvarl::sysid
