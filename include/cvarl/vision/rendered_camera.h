// The real environment's camera: renders each robot's view of the world
// with MuJoCo (vision/renderer.h), adds the configured pixel noise, and
// extracts the features by colour segmentation (vision/segmentation.h).
// Works with the state of any physics (MuJoCo or kinematic). Owns a GL
// context: use each camera from one thread at a time (it makes its context
// current before every frame, so several cameras may share a thread).
//
// With real.render_threads = k > 1, observe_all() renders robot i on lane
// i mod k: lane 0 is the calling thread, lanes 1..k-1 are worker threads the
// camera owns, each with its own GL context, model copy and segmenter. The
// noise seeds are drawn in robot order before the lanes start, so frames and
// features are byte-identical to the sequential loop (docs/real.md).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <random>
#include <span>
#include <thread>
#include <vector>

#include "cvarl/vision/camera.h"
#include "cvarl/vision/renderer.h"
#include "cvarl/vision/segmentation.h"
#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"

namespace cvarl::vision {

class RenderedCamera final : public Camera {
 public:
  // Throws RunError when no GL backend starts (also on a worker lane).
  RenderedCamera(const world::WorldSpec& spec, const world::RealSpec& real, std::uint64_t seed = 0);
  ~RenderedCamera() override;
  RenderedCamera(const RenderedCamera&) = delete;
  RenderedCamera& operator=(const RenderedCamera&) = delete;

  void observe(const world::WorldState& state, int robot, world::Observation& out) override;
  // Every robot's observation; on the lanes in parallel when render_threads > 1.
  void observe_all(const world::WorldState& state, std::span<world::Observation> out) override;
  void reset(std::uint64_t seed) override;

  // The last image segmented (after noise), RGB, top row first: of the
  // robot of the last observe(), or of the last robot of observe_all().
  const cv::Mat& last_image() const { return images_[static_cast<size_t>(last_robot_)]; }
  // The last image segmented for `robot` by either call.
  const cv::Mat& image_of(int robot) const { return images_.at(static_cast<size_t>(robot)); }
  SceneRenderer& renderer() { return renderer_; }
  Segmenter& segmenter() { return segmenter_; }
  // Lanes observe_all() uses: 1 + the worker threads.
  int lanes() const { return lanes_; }

 private:
  struct Worker;
  // Render + noise + segment robot `robot` with a lane's renderer and segmenter.
  void observe_with(SceneRenderer& renderer, Segmenter& segmenter, cv::Mat& noise,
                    const world::WorldState& state, int robot, std::uint64_t noise_seed,
                    world::Observation& out);
  void worker_loop(Worker& w);
  void stop_workers();

  SceneRenderer renderer_;
  Segmenter segmenter_;
  double pixel_noise_ = 0;
  std::mt19937_64 rng_;
  std::vector<cv::Mat> images_;  // per robot
  int last_robot_ = 0;
  cv::Mat noise_;

  // --- parallel lanes (empty when render_threads = 1) ---
  int lanes_ = 1;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  std::uint64_t generation_ = 0;  // bumped for every observe_all job
  int pending_ = 0;               // workers still busy with the current job
  bool stop_ = false;
  // The current job, read by the workers while pending_ > 0.
  const world::WorldState* job_state_ = nullptr;
  std::span<world::Observation> job_out_;
  std::vector<std::uint64_t> job_seeds_;
};

// Segmentation settings for a real spec: a 3x3 median filter when the
// pixels are noisy, the camera's min_pixels as a floor of the minimum areas.
SegmentationParams segmentation_params_for(const world::WorldSpec& spec,
                                           const world::RealSpec& real);

}  // namespace cvarl::vision
