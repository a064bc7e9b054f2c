// FNV-1a over the bytes of every robot pose and speed and the ball state,
// step after step: two runs with the same hash went through bit-identical
// states. The determinism tests compare these.
#pragma once

#include <cstdint>

#include "cvarl/world/types.h"

namespace cvarl::world {

class TrajectoryHash {
 public:
  void add(const WorldState& state);
  void add_bytes(const void* data, std::size_t size);
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;  // FNV-1a 64-bit offset basis
};

}  // namespace cvarl::world
