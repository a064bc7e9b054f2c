// Factories for the environments: the computer simulation (kinematic
// physics + analytic pinhole camera).
#pragma once

#include <memory>

#include "cvarl/env/env.h"

namespace cvarl::experiment {

std::unique_ptr<env::Env> make_sim_env(const world::WorldSpec& spec);

}  // namespace cvarl::experiment
