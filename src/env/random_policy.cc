#include "cvarl/env/random_policy.h"

#include <algorithm>

namespace cvarl::env {

RandomHoldPolicy::RandomHoldPolicy(int num_robots, std::uint64_t seed, int max_hold)
    : rng_(seed), max_hold_(std::max(1, max_hold)), current_(num_robots), left_(num_robots, 0) {}

void RandomHoldPolicy::reset(std::uint64_t seed) {
  rng_.seed(seed);
  std::fill(left_.begin(), left_.end(), 0);
}

void RandomHoldPolicy::act(std::span<world::Action> out) {
  for (size_t i = 0; i < current_.size() && i < out.size(); ++i) {
    if (left_[i] <= 0) {
      current_[i] = world::kActions[uniform_int(rng_, world::kNumActions)];
      left_[i] = 1 + uniform_int(rng_, max_hold_);
    }
    --left_[i];
    out[i] = current_[i];
  }
}

}  // namespace cvarl::env
