#include "cvarl/env/simulation_env.h"

#include "cvarl/vision/pinhole_camera.h"
#include "cvarl/world/kinematic_physics.h"

namespace cvarl::env {

Env make_simulation_env(const world::WorldSpec& spec) {
  return Env(spec, std::make_unique<world::KinematicPhysics>(spec),
             std::make_unique<vision::PinholeCamera>(spec));
}

}  // namespace cvarl::env
