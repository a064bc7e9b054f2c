// Beyond the paper: a state estimator that knows its robot's latency.
//
// The real robots act on every command `[real] latency_steps` control
// periods late (the simulation's act at once). The simulation's models,
// which "keep" uses in the real world, predict each target's features from
// the action that acts in the period; fed the command just chosen, they
// are a period off in the real world. With `[learn] real_lookahead` every
// robot's estimator is fed the command that acts now instead: the one
// chosen `steps` periods ago, and stop before the first, as MuJoCo's
// robots do (docs/learning.md).
#pragma once

#include <memory>

#include "cvarl/experiment/state_source.h"

namespace cvarl::experiment {

// `inner` committed each action `steps` commits late (Action{} for the
// first `steps`); segments are inner's. steps = 0 returns inner.
//
// look_ahead (`[learn] real_lookahead`): after every observe(), the state is
// inner's prediction of itself once the `steps` pending commands have
// acted (StateSource::look_ahead). A robot that acts a period late then
// chooses its command on the state of the period in which the command will
// act, which is what the simulation's policy was learned on: the robots'
// local predictive models bridge their latency. Without it the state is
// inner's own.
std::unique_ptr<StateSource> with_action_delay(std::unique_ptr<StateSource> inner, int steps,
                                               bool look_ahead = false);

}  // namespace cvarl::experiment
