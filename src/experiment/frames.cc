#include "cvarl/experiment/frames.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/vision/rendered_camera.h"
#include "png_encode.h"

namespace cvarl::experiment {

namespace {

const char* kind_name(world::TargetKind k) {
  switch (k) {
    case world::TargetKind::Ball:
      return "ball";
    case world::TargetKind::Goal:
      return "goal";
    case world::TargetKind::Robot:
      return "robot";
  }
  return "ball";
}

}  // namespace

void write_frames(const std::filesystem::path& dir, const ExperimentConfig& cfg,
                  const TrialRecord& trial, int count) {
  if (trial.empty() || count <= 0) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create: " + ec.message());
  vision::RenderedCamera camera(cfg.world, cfg.real, 0);
  nlohmann::json index = nlohmann::json::array();
  const size_t steps = trial.size();
  const size_t n = std::min(static_cast<size_t>(count), steps);
  world::Observation obs;
  for (size_t k = 0; k < n; ++k) {
    size_t t = n == 1 ? 0 : k * (steps - 1) / (n - 1);
    for (size_t r = 0; r < cfg.world.robots.size(); ++r) {
      camera.observe(trial[t].state, static_cast<int>(r), obs);
      const cv::Mat& rgb = camera.last_image();  // 8-bit RGB
      const std::string png = encode_png_rgb(rgb.data, rgb.cols, rgb.rows, rgb.step[0]);
      std::string name = fmt::format("{}_{:04d}.png", cfg.world.robots[r].name, t);
      write_file_atomic(dir / name, png);
      nlohmann::json targets = nlohmann::json::array();
      for (const auto& f : obs.targets) {
        std::vector<double> v(f.v.begin(), f.v.begin() + f.size());
        targets.push_back({{"kind", kind_name(f.kind)}, {"visible", f.visible}, {"features", v}});
      }
      index.push_back({{"t", t}, {"robot", cfg.world.robots[r].name}, {"image", name}, {"targets", targets}});
    }
  }
  write_file_atomic(dir / "index.json", index.dump(1) + "\n");
}

}  // namespace cvarl::experiment
