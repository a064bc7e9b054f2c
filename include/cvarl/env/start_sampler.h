// Start states of a trial: every robot's pose uniform in its start region
// (x, y, theta), then the ball uniform in ball_start, at rest. Draws that
// overlap an earlier robot, leave the field, or put the ball against a
// robot are rejected and redrawn (docs/world.md, "Trials").
#pragma once

#include "cvarl/core/random.h"
#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::env {

// Throws InputError when 10000 draws find no valid start (regions that
// force an overlap).
world::WorldState sample_start_state(const world::WorldSpec& spec, Rng& rng);

}  // namespace cvarl::env
