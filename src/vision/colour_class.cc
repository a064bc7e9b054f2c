// HSV classes for the colours of a world (vision/segmentation.h).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "cvarl/vision/segmentation.h"

namespace cvarl::vision {
namespace {
constexpr int kMaxHueTol = 8;  // OpenCV hue units (2 degrees)
constexpr int kMinHueTol = 2;
constexpr double kAchromaticSat = 0.25;  // colours less saturated are greys
}  // namespace

ColourClass colour_class(const std::array<double, 3>& rgb, int hue_tol, double sat_fraction) {
  const double r = rgb[0], g = rgb[1], b = rgb[2];
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const double d = mx - mn;
  double h = 0;  // degrees
  if (d > 0) {
    if (mx == r) {
      h = 60.0 * std::fmod((g - b) / d + 6.0, 6.0);
    } else if (mx == g) {
      h = 60.0 * ((b - r) / d + 2.0);
    } else {
      h = 60.0 * ((r - g) / d + 4.0);
    }
  }
  const double s = mx > 0 ? d / mx : 0;
  ColourClass c;
  if (s < kAchromaticSat) {
    // Lit between a face in shadow (ambient 0.3, less in dim scenes) and
    // full light (1.0, more in bright scenes).
    c.achromatic = true;
    c.max_sat = 60;
    c.min_sat = 0;
    c.min_val = std::max(6, static_cast<int>(std::lround(0.2 * 255.0 * mx)));
    c.max_val = std::min(255, static_cast<int>(std::lround(1.15 * 255.0 * mx)) + 8);
    return c;
  }
  c.hue = static_cast<int>(std::lround(h / 2.0)) % 180;
  c.hue_tol = hue_tol;
  c.min_sat = std::max(60, static_cast<int>(std::lround(255.0 * s * sat_fraction)));
  c.min_val = 30;
  return c;
}

// Each class's hue tolerance is narrowed to stay clear of every other class
// of the palette (ball orange and goal yellow are only 24 degrees apart).
Palette palette_for(const world::WorldSpec& spec) {
  Palette p;
  p.ball = colour_class(spec.ball.colour);
  p.goal = colour_class(spec.goal.colour);
  for (const world::RobotSpec& r : spec.robots) {
    p.robots.push_back(
        {colour_class(r.colour), colour_class(r.marker_front), colour_class(r.marker_back)});
  }
  std::vector<ColourClass*> all = {&p.ball, &p.goal};
  for (Palette::Robot& r : p.robots) {
    all.push_back(&r.body);
    all.push_back(&r.front);
    all.push_back(&r.back);
  }
  std::vector<int> tol(all.size(), kMaxHueTol);
  for (size_t i = 0; i < all.size(); ++i) {
    for (size_t j = 0; j < all.size(); ++j) {
      const int d = std::abs(all[i]->hue - all[j]->hue);
      const int dist = std::min(d, 180 - d);
      if (dist == 0 || all[i]->achromatic || all[j]->achromatic) continue;
      tol[i] = std::min(tol[i], std::max(kMinHueTol, dist / 2 - 1));
    }
  }
  for (size_t i = 0; i < all.size(); ++i) all[i]->hue_tol = tol[i];
  return p;
}

}  // namespace cvarl::vision
