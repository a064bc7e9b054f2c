// A camera turns the world (poses, or a rendered image of them) into one
// robot's per-target features. Implementations: the analytic pinhole camera
// (vision/pinhole_camera.h) and the rendered camera with OpenCV segmentation
// (vision/rendered_camera.h).
#pragma once

#include <cstdint>
#include <span>

#include "cvarl/world/types.h"

namespace cvarl::vision {

class Camera {
 public:
  virtual ~Camera() = default;
  // Fills `out` (targets in the order of world::Observation) for robot `robot`.
  virtual void observe(const world::WorldState& state, int robot, world::Observation& out) = 0;
  // Fills out[i] for every robot i < out.size(): what Env does every step.
  // The default observes them in order; a camera may work on them in
  // parallel but must give the same result as that loop.
  virtual void observe_all(const world::WorldState& state, std::span<world::Observation> out) {
    for (size_t i = 0; i < out.size(); ++i) observe(state, static_cast<int>(i), out[i]);
  }
  // Reseeds the camera's own noise engine (Env::reset calls it with a
  // seed derived from the episode seed). Cameras without randomness ignore it.
  virtual void reset(std::uint64_t /*seed*/) {}
};

}  // namespace cvarl::vision
