#include "cvarl/experiment/sim_env.h"

#include <algorithm>

#include "cvarl/experiment/state_source.h"
#include "cvarl/vision/pinhole_camera.h"
#include "cvarl/world/kinematic_physics.h"

namespace cvarl::experiment {

std::unique_ptr<vision::PinholeCamera> make_experiment_camera(const world::WorldSpec& spec,
                                                              std::uint64_t seed) {
  auto camera = std::make_unique<vision::PinholeCamera>(spec, seed);
  const int robots = static_cast<int>(spec.robots.size());
  for (int r = 0; r < robots; ++r) {
    const std::vector<int> read = modelled_targets(spec, r);
    for (int t = 0; t < world::num_targets(robots); ++t) {
      if (std::find(read.begin(), read.end(), t) == read.end()) camera->skip(r, t);
    }
  }
  return camera;
}

std::unique_ptr<env::Env> make_sim_env(const world::WorldSpec& spec) {
  return std::make_unique<env::Env>(spec, std::make_unique<world::KinematicPhysics>(spec),
                                    make_experiment_camera(spec, 0));
}

}  // namespace cvarl::experiment
