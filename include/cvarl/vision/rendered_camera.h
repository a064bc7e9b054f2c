// The real environment's camera: renders each robot's view of the world
// with MuJoCo (vision/renderer.h), adds the configured pixel noise, and
// extracts the features by colour segmentation (vision/segmentation.h).
// Works with the state of any physics (MuJoCo or kinematic). Owns a GL
// context: use each camera from one thread at a time (it makes its context
// current before every frame, so several cameras may share a thread).
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "cvarl/vision/camera.h"
#include "cvarl/vision/renderer.h"
#include "cvarl/vision/segmentation.h"
#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"

namespace cvarl::vision {

class RenderedCamera final : public Camera {
 public:
  // Throws RunError when no GL backend starts.
  RenderedCamera(const world::WorldSpec& spec, const world::RealSpec& real, std::uint64_t seed = 0);
  RenderedCamera(const RenderedCamera&) = delete;
  RenderedCamera& operator=(const RenderedCamera&) = delete;

  void observe(const world::WorldState& state, int robot, world::Observation& out) override;
  void reset(std::uint64_t seed) override;

  // The last image segmented (after noise), RGB, top row first: of the
  // robot of the last observe().
  const cv::Mat& last_image() const { return images_[static_cast<size_t>(last_robot_)]; }
  // The last image segmented for `robot`.
  const cv::Mat& image_of(int robot) const { return images_.at(static_cast<size_t>(robot)); }
  SceneRenderer& renderer() { return renderer_; }
  Segmenter& segmenter() { return segmenter_; }

 private:
  SceneRenderer renderer_;
  Segmenter segmenter_;
  double pixel_noise_ = 0;
  std::mt19937_64 rng_;
  std::vector<cv::Mat> images_;  // per robot
  int last_robot_ = 0;
  cv::Mat noise_;
};

// Segmentation settings for a real spec: a 3x3 median filter when the
// pixels are noisy, the camera's min_pixels as a floor of the minimum areas.
SegmentationParams segmentation_params_for(const world::WorldSpec& spec,
                                           const world::RealSpec& real);

}  // namespace cvarl::vision
