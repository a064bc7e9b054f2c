// Platform-independent random draws: every draw in cvarl comes from a
// std::mt19937_64 (whose output sequence the C++ standard fixes bit for bit)
// mapped by the hand-written functions below, so a seed gives byte-identical
// runs on every platform (std::uniform_*_distribution and
// std::normal_distribution are implementation-defined).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace cvarl {

using Rng = std::mt19937_64;

// SplitMix64 finaliser: derives independent seeds (per trial, per episode,
// per camera).
inline std::uint64_t mix_seed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) with 53 random bits. Consumes one engine output.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

inline double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

// Uniform integer in [0, n), n > 0 (floor of a 53-bit uniform times n; bias
// below n * 2^-53). Consumes one engine output. The product is below n for
// every int n, so the final guard never changes a draw.
inline int uniform_int(Rng& rng, int n) {
  const int k = static_cast<int>(uniform01(rng) * n);
  return k < n ? k : n - 1;
}

// Two independent standard normals by Marsaglia's polar method: a point
// uniform in the unit disc (rejection from the square, accepted with
// probability pi/4) scaled by sqrt(-2 ln s / s). One log and one sqrt per
// pair and no trigonometry, about half the cost per draw of Box-Muller with
// one output (docs/world.md, "Camera noise").
struct NormalPair {
  double a = 0, b = 0;
};
inline NormalPair normal_pair(Rng& rng) {
  for (;;) {
    const double x = 2.0 * uniform01(rng) - 1.0;
    const double y = 2.0 * uniform01(rng) - 1.0;
    const double s = x * x + y * y;
    if (s >= 1.0 || s == 0.0) continue;
    const double k = std::sqrt(-2.0 * std::log(s) / s);
    return {x * k, y * k};
  }
}

}  // namespace cvarl
