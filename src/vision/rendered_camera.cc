#include "cvarl/vision/rendered_camera.h"

#include <algorithm>
#include <cmath>

namespace cvarl::vision {

SegmentationParams segmentation_params_for(const world::WorldSpec& spec,
                                           const world::RealSpec& real) {
  SegmentationParams p;
  const int floor_px = static_cast<int>(std::ceil(spec.camera.min_pixels));
  p.min_ball_px = std::max(p.min_ball_px, floor_px);
  p.min_goal_px = std::max(p.min_goal_px, floor_px);
  p.min_robot_px = std::max(p.min_robot_px, floor_px);
  if (real.pixel_noise > 0) p.median_blur = 3;
  return p;
}

RenderedCamera::RenderedCamera(const world::WorldSpec& spec, const world::RealSpec& real,
                               std::uint64_t seed)
    : renderer_(spec, real),
      segmenter_(palette_for(spec), segmentation_params_for(spec, real)),
      pixel_noise_(real.pixel_noise),
      images_(std::max<size_t>(1, spec.robots.size())) {
  reset(seed);
}

void RenderedCamera::reset(std::uint64_t seed) { rng_.seed(seed ^ 0x72656e6465726564ULL); }

void RenderedCamera::observe(const world::WorldState& state, int robot, world::Observation& out) {
  const cv::Mat& frame = renderer_.render(state, robot);  // throws for a bad robot
  cv::Mat& image = images_[static_cast<size_t>(robot)];
  if (pixel_noise_ > 0) {
    // OpenCV's generator, seeded from ours: one draw of rng_ per frame.
    cv::RNG cv_rng(rng_());
    noise_.create(frame.size(), CV_16SC3);
    cv_rng.fill(noise_, cv::RNG::NORMAL, 0.0, pixel_noise_);
    frame.convertTo(image, CV_16SC3);
    image += noise_;
    image.convertTo(image, CV_8UC3);  // saturates to 0..255
  } else {
    frame.copyTo(image);
  }
  segmenter_.extract(image, robot, out);
  last_robot_ = robot;
}

}  // namespace cvarl::vision
