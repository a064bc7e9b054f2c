// The analytic camera of the computer simulation: projects the ball, the
// goal mouth and the other robots of a WorldState through each robot's
// pinhole camera (vision/pinhole_projection.h) into the features of
// world/types.h. docs/world.md defines every feature; in short:
//   ball  (4): centroid x, y and width, height of the sphere's image box
//              clipped to the image;
//   goal (11): the 4 mouth corners (bottom-left, top-left, top-right,
//              bottom-right as seen from the field) clamped to [-1, 1]; the
//              centroid and area fraction of the visible part of the mouth;
//   robot (5): the clipped image box of its body (centroid, width, height)
//              and the heading cue (u_front - u_back) / box width of its
//              two top markers, clamped to [-1, 1].
// A target is out of view (visible = false, all entries 0) when it lies
// behind the camera or outside the image, its clipped image covers fewer
// than camera.min_pixels px^2, or the ray to its centre (ball, goal
// centroid, robot centre) passes through another robot's body. Optional
// seeded Gaussian noise (camera.noise_std) on visible entries.
#pragma once

#include <vector>

#include "cvarl/core/random.h"
#include "cvarl/vision/camera.h"
#include "cvarl/vision/pinhole_projection.h"
#include "cvarl/world/robot_body.h"
#include "cvarl/world/spec.h"

namespace cvarl::vision {

class PinholeCamera final : public Camera {
 public:
  explicit PinholeCamera(world::WorldSpec spec, std::uint64_t seed = 0);
  void observe(const world::WorldState& state, int robot, world::Observation& out) override;
  void observe_all(const world::WorldState& state, std::span<world::Observation> out) override;
  void reset(std::uint64_t seed) override;
  // Declares that nobody reads `robot`'s target `target_index` (an index
  // into world::Observation::targets): from then on it is reported out of
  // view (visible = false, entries 0) without being computed and draws no
  // noise. The experiment skips what no state source reads (the passer's
  // goal), which saves a fifth of the camera's work.
  void skip(int robot, int target_index);

 private:
  void update_boxes(const world::WorldState& state);
  void observe_with_boxes(const world::WorldState& state, int robot, world::Observation& out);
  void observe_ball(const world::WorldState& state, int robot, world::Features& f) const;
  void observe_goal(int robot, world::Features& f) const;
  void observe_robot(int robot, int target, world::Features& f) const;
  // Whether the segment camera -> (x, y, z) passes through a robot other
  // than the observer and `except`.
  bool occluded(int observer, int except, double x, double y, double z) const;
  void add_noise(world::Features& f);

  world::WorldSpec spec_;
  Rng rng_;
  CameraFrame frame_;                  // of the robot being observed from
  std::vector<world::BodyBox> boxes_;  // every robot's body this step
  double cos_tilt_, sin_tilt_, focal_px_;
  std::vector<std::vector<char>> skipped_;  // [robot][target index]
};

}  // namespace cvarl::vision
