// The estimating phase's random behaviour (paper Sec. 2.2: robots move
// randomly before they have policies). Each robot picks one of the 7
// actions uniformly and holds it for a uniform 1..max_hold control steps
// (default 10), then draws again. Holding actions excites the slower
// dynamics (turning, rolling) better than a fresh action every 0.1 s, which
// gives the identification richer data (docs/world.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cvarl/core/random.h"
#include "cvarl/world/types.h"

namespace cvarl::env {

class RandomHoldPolicy {
 public:
  RandomHoldPolicy(int num_robots, std::uint64_t seed, int max_hold = 10);
  void reset(std::uint64_t seed);
  // Writes one action per robot into `out` (size num_robots).
  void act(std::span<world::Action> out);

 private:
  Rng rng_;
  int max_hold_;
  std::vector<world::Action> current_;
  std::vector<int> left_;
};

}  // namespace cvarl::env
