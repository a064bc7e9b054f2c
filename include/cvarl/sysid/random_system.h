// Random stable innovation-form systems of known order and their simulated
// data: the ground truth the identification is tested and benchmarked on.
#pragma once

#include <cstdint>
#include <vector>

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

// One system of the benchmark class that identification is judged on
// without being tuned for it (docs/sysid.md, "Systems of the benchmark
// class"), and the length of its record:
// - n in 2..8, m in 1..3, q in 1..5, each uniform;
// - eigenvalues of A of modulus 0.45-0.95, real ones (either sign) and complex
//   pairs of angle 0.2-2.5 rad, half of them with a modulus within 0.04 of the
//   previous block's (similar moduli side by side);
// - a random change of basis with singular values in [0.5, 2];
// - B and C standard normal, D of size 0.3, K of size 0.3 shrunk by 0.7 until
//   A - K C is stable;
// - innovation standard deviation 0.05-0.3 per output (a correlated R);
// - N = 3000 or 20000 samples in one episode, white unit inputs.
// Same seed, same system and length.
struct ClassSystem {
  Model system;
  long rows = 0;
  double noise = 0.0;  // innovation standard deviation
};
ClassSystem class_system(std::uint64_t seed);

// Simulates `episodes` episodes of `rows` samples each, with white Gaussian
// inputs of unit variance around u_mean and innovations e ~ N(0, R), after a
// burn-in of 500 steps so every episode starts stationary. Deterministic in
// `seed`.
Dataset simulate(const Model& system, int episodes, long rows, std::uint64_t seed);

// simulate() together with the innovations e(t) it drew (one rows x q
// matrix per episode): the errors of the true system's own one-step
// predictor on that record, so their mean square is the noise floor a
// model's one-step MSE is judged against on the same data.
struct SimulatedRecord {
  Dataset data;
  std::vector<Eigen::MatrixXd> innovations;
  // Mean over outputs and samples t >= skip of every episode of e(t)^2.
  double floor(long skip = 0) const;
};
SimulatedRecord simulate_record(const Model& system, int episodes, long rows,
                                std::uint64_t seed);

// System i of set s of the benchmark class has seed 1000003 s + i (the sets
// of tests/sysid/class_systems_test.cc, `cvarl bench systems`, bench/).
std::uint64_t class_seed(int set, int i);
// The record it is identified on: one episode of c.rows samples,
// simulate(c.system, 1, c.rows, seed ^ 0xabcdef).
Dataset class_training_record(const ClassSystem& c, std::uint64_t seed);
// A fresh record of `rows` samples to judge it on, with its innovations.
SimulatedRecord class_validation_record(const ClassSystem& c, std::uint64_t seed, long rows);

}  // namespace cvarl::sysid
