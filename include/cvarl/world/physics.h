// The physics interface both environments implement: the fast kinematic
// world (world/kinematic_physics.h) and the MuJoCo world (world/mujoco_physics.h).
// A physics moves robots and the ball; it knows nothing of cameras or rewards.
#pragma once

#include <span>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::world {

class Physics {
 public:
  virtual ~Physics() = default;
  // Places robots and ball at `initial` (velocities as given) and clears contacts.
  virtual void reset(const WorldState& initial, std::uint64_t seed) = 0;
  // Advances one control period (spec.control_period) under `actions`, one
  // per robot; fills state().contacts for this step.
  virtual void step(std::span<const Action> actions) = 0;
  virtual const WorldState& state() const = 0;
};

}  // namespace cvarl::world
