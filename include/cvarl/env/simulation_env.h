// The computer-simulation environment of the paper: the kinematic world
// (world/kinematic_physics.h) seen through the analytic pinhole cameras
// (vision/pinhole_camera.h), judged by the shared referee.
#pragma once

#include "cvarl/env/env.h"

namespace cvarl::env {

Env make_simulation_env(const world::WorldSpec& spec);

}  // namespace cvarl::env
