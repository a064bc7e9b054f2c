// A camera turns the world (poses, or a rendered image of them) into one
// robot's per-target features. Implementations: the analytic pinhole camera
// (vision/pinhole_camera.h) and the rendered camera with OpenCV segmentation
// (vision/rendered_camera.h).
#pragma once

#include "cvarl/world/types.h"

namespace cvarl::vision {

class Camera {
 public:
  virtual ~Camera() = default;
  // Fills `out` (targets in the order of world::Observation) for robot `robot`.
  virtual void observe(const world::WorldState& state, int robot, world::Observation& out) = 0;
};

}  // namespace cvarl::vision
