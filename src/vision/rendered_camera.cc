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

// A worker lane: its own thread, GL context (inside the renderer, created
// and used on that thread only), model copy, segmenter and noise buffer.
struct RenderedCamera::Worker {
  explicit Worker(int lane_index) : lane(lane_index) {}
  int lane;
  std::thread thread;
  std::unique_ptr<SceneRenderer> renderer;
  std::unique_ptr<Segmenter> segmenter;
  cv::Mat noise;
  bool ready = false;             // set (under mutex_) once the lane is up or failed
  std::exception_ptr init_error;  // why the lane did not start
  std::exception_ptr error;       // from the current job
};

RenderedCamera::RenderedCamera(const world::WorldSpec& spec, const world::RealSpec& real,
                               std::uint64_t seed)
    : renderer_(spec, real),
      segmenter_(palette_for(spec), segmentation_params_for(spec, real)),
      pixel_noise_(real.pixel_noise),
      images_(std::max<size_t>(1, spec.robots.size())) {
  reset(seed);
  const int robots = static_cast<int>(spec.robots.size());
  const int lanes = std::max(1, std::min(real.render_threads, robots));
  lanes_ = lanes;
  // Lanes start one at a time: GL context creation and MJCF compilation
  // touch process-wide state (the GL loader, the environment) and run while
  // this thread waits. `spec` and `real` outlive the waits.
  for (int lane = 1; lane < lanes; ++lane) {
    auto w = std::make_unique<Worker>(lane);
    Worker* wp = w.get();
    workers_.push_back(std::move(w));
    wp->thread = std::thread([this, wp, &spec, &real] {
      try {
        wp->renderer = std::make_unique<SceneRenderer>(spec, real);
        wp->segmenter =
            std::make_unique<Segmenter>(palette_for(spec), segmentation_params_for(spec, real));
      } catch (...) {
        wp->init_error = std::current_exception();
        wp->renderer.reset();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        wp->ready = true;
      }
      done_cv_.notify_all();
      if (!wp->init_error) worker_loop(*wp);
      wp->renderer.reset();  // its GL context is this thread's
    });
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [wp] { return wp->ready; });
    if (wp->init_error) {
      std::exception_ptr e = wp->init_error;
      lock.unlock();
      stop_workers();  // the lanes started so far
      std::rethrow_exception(e);
    }
  }
}

RenderedCamera::~RenderedCamera() { stop_workers(); }

void RenderedCamera::stop_workers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) {
    if (w->thread.joinable()) w->thread.join();
  }
  workers_.clear();
  lanes_ = 1;
}

void RenderedCamera::reset(std::uint64_t seed) { rng_.seed(seed ^ 0x72656e6465726564ULL); }

void RenderedCamera::observe_with(SceneRenderer& renderer, Segmenter& segmenter, cv::Mat& noise,
                                  const world::WorldState& state, int robot,
                                  std::uint64_t noise_seed, world::Observation& out) {
  const cv::Mat& frame = renderer.render(state, robot);
  cv::Mat& image = images_[static_cast<size_t>(robot)];
  if (pixel_noise_ > 0) {
    // OpenCV's generator, seeded from ours: one draw of rng_ per frame.
    cv::RNG cv_rng(noise_seed);
    noise.create(frame.size(), CV_16SC3);
    cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, pixel_noise_);
    frame.convertTo(image, CV_16SC3);
    image += noise;
    image.convertTo(image, CV_8UC3);  // saturates to 0..255
  } else {
    frame.copyTo(image);
  }
  segmenter.extract(image, robot, out);
}

void RenderedCamera::observe(const world::WorldState& state, int robot, world::Observation& out) {
  if (robot < 0 || robot >= static_cast<int>(images_.size())) {
    renderer_.render(state, robot);  // throws the renderer's error for a bad robot
  }
  const std::uint64_t seed = pixel_noise_ > 0 ? rng_() : 0;
  observe_with(renderer_, segmenter_, noise_, state, robot, seed, out);
  last_robot_ = robot;
}

void RenderedCamera::observe_all(const world::WorldState& state,
                                 std::span<world::Observation> out) {
  const int n = static_cast<int>(out.size());
  if (workers_.empty() || n < 2 || n > static_cast<int>(images_.size())) {
    Camera::observe_all(state, out);
    return;
  }
  // The seeds the sequential loop would draw, in robot order.
  job_seeds_.assign(static_cast<size_t>(n), 0);
  if (pixel_noise_ > 0) {
    for (auto& s : job_seeds_) s = rng_();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_state_ = &state;
    job_out_ = out;
    pending_ = static_cast<int>(workers_.size());
    for (auto& w : workers_) w->error = nullptr;
    ++generation_;
  }
  start_cv_.notify_all();
  std::exception_ptr mine;
  try {
    for (int r = 0; r < n; r += lanes()) {
      observe_with(renderer_, segmenter_, noise_, state, r, job_seeds_[static_cast<size_t>(r)],
                   out[static_cast<size_t>(r)]);
    }
  } catch (...) {
    mine = std::current_exception();
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [this] { return pending_ == 0; });
    job_state_ = nullptr;
  }
  if (mine) std::rethrow_exception(mine);
  for (auto& w : workers_) {
    if (w->error) std::rethrow_exception(w->error);
  }
  last_robot_ = n - 1;
}

void RenderedCamera::worker_loop(Worker& w) {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    try {
      const int n = static_cast<int>(job_out_.size());
      for (int r = w.lane; r < n; r += lanes()) {
        observe_with(*w.renderer, *w.segmenter, w.noise, *job_state_, r,
                     job_seeds_[static_cast<size_t>(r)], job_out_[static_cast<size_t>(r)]);
      }
    } catch (...) {
      w.error = std::current_exception();
    }
    bool last = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last = --pending_ == 0;
    }
    if (last) done_cv_.notify_all();
  }
}

}  // namespace cvarl::vision
