// Small fixed-capacity polygon clipping for the pinhole camera: clip a
// polygon in camera coordinates to the near plane, then its projection to
// the image rectangle; shoelace area and centroid. No heap allocation.
#pragma once

#include <array>

#include "cvarl/vision/pinhole_projection.h"

namespace cvarl::vision {

struct Polygon2 {
  static constexpr int kMax = 16;
  std::array<double, kMax> u{}, v{};
  int n = 0;
  void push(double pu, double pv) {
    if (n < kMax) {
      u[n] = pu;
      v[n] = pv;
      ++n;
    }
  }
};

// Clips the camera-space polygon `pts` (count n <= 8) to z >= kNearPlane and
// projects what is left into pixels.
Polygon2 project_clipped(const CameraFrame& frame, const CameraPoint* pts, int n);

// Sutherland-Hodgman clip to [0, width] x [0, height].
Polygon2 clip_to_image(const Polygon2& poly, double width, double height);

struct AreaCentroid {
  double area = 0;  // px^2, >= 0
  double u = 0, v = 0;
};
AreaCentroid area_centroid(const Polygon2& poly);

}  // namespace cvarl::vision
