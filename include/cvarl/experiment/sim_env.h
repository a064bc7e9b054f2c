// Factories for the environments: the computer simulation (kinematic
// physics + analytic pinhole camera).
#pragma once

#include <memory>

#include "cvarl/env/env.h"
#include "cvarl/vision/pinhole_camera.h"

namespace cvarl::experiment {

// The analytic camera of the experiment: it skips every target no state
// source reads (targets outside modelled_targets(spec, robot): the passer's
// goal), reporting it out of view. `cvarl simulate`
// (env::make_simulation_env) observes everything.
std::unique_ptr<vision::PinholeCamera> make_experiment_camera(const world::WorldSpec& spec,
                                                              std::uint64_t seed);

// Kinematic physics and make_experiment_camera.
std::unique_ptr<env::Env> make_sim_env(const world::WorldSpec& spec);

}  // namespace cvarl::experiment
