// Platform-independent random draws for the learn module.
//
// The standard distributions (std::uniform_real_distribution, ...) are allowed
// to differ between standard libraries, so the same seed could give different
// runs on different machines. Every draw in cvarl::learn goes through these
// two functions instead; they depend only on the 64-bit output of
// std::mt19937_64, which the standard fixes bit for bit.
#pragma once

#include <cstdint>
#include <random>

namespace cvarl::learn {

// A uniform double in [0, 1) with 53 random bits. Consumes one engine output.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// A uniform integer in [0, n), n >= 1. Consumes one engine output. The bias
// is below n / 2^53, far below anything a learning run can detect.
inline int uniform_index(std::mt19937_64& rng, int n) {
  int i = static_cast<int>(uniform01(rng) * n);
  return i < n ? i : n - 1;
}

}  // namespace cvarl::learn
