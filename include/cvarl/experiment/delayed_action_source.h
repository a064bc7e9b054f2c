// Beyond the paper: a state estimator that knows its robot's latency.
//
// The real robots act on every command `[real] latency_steps` control
// periods late (the simulation's act at once). The simulation's models,
// which "keep" uses in the real world, predict each target's features from
// the action that acts in the period; fed the command just chosen, they
// are a period off in the real world. `[learn] real_action_delay = true`
// feeds every robot's estimator the command that acts now instead: the one
// chosen `steps` periods ago, and stop before the first, as MuJoCo's
// robots do (docs/real.md, session 19).
#pragma once

#include <memory>

#include "cvarl/experiment/state_source.h"

namespace cvarl::experiment {

// `inner` committed each action `steps` commits late (Action{} for the
// first `steps`); state and segments are inner's. steps = 0 returns inner.
std::unique_ptr<StateSource> with_action_delay(std::unique_ptr<StateSource> inner, int steps);

}  // namespace cvarl::experiment
