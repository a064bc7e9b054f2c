#include "cvarl/experiment/sim_env.h"

#include "cvarl/vision/pinhole_camera.h"
#include "cvarl/world/kinematic_physics.h"

namespace cvarl::experiment {

std::unique_ptr<env::Env> make_sim_env(const world::WorldSpec& spec) {
  return std::make_unique<env::Env>(spec, std::make_unique<world::KinematicPhysics>(spec),
                                    std::make_unique<vision::PinholeCamera>(spec));
}

}  // namespace cvarl::experiment
