#include "cvarl/vision/projection_clip.h"

#include <cmath>

namespace cvarl::vision {

Polygon2 project_clipped(const CameraFrame& frame, const CameraPoint* pts, int n) {
  Polygon2 out;
  for (int i = 0; i < n; ++i) {
    const CameraPoint& a = pts[i];
    const CameraPoint& b = pts[(i + 1) % n];
    const bool a_in = a.z >= kNearPlane;
    const bool b_in = b.z >= kNearPlane;
    if (a_in) out.push(frame.u(a), frame.v(a));
    if (a_in != b_in) {
      const double t = (kNearPlane - a.z) / (b.z - a.z);
      const CameraPoint m{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), kNearPlane};
      out.push(frame.u(m), frame.v(m));
    }
  }
  return out;
}

namespace {

// One Sutherland-Hodgman pass against the half-plane sign * (coord - limit) <= 0
// on axis 0 (u) or 1 (v).
Polygon2 clip_pass(const Polygon2& in, int axis, double limit, double sign) {
  Polygon2 out;
  if (in.n == 0) return out;
  auto coord = [&](int i) { return axis == 0 ? in.u[i] : in.v[i]; };
  for (int i = 0; i < in.n; ++i) {
    const int j = (i + 1) % in.n;
    const double da = sign * (coord(i) - limit);
    const double db = sign * (coord(j) - limit);
    if (da <= 0) out.push(in.u[i], in.v[i]);
    if ((da <= 0) != (db <= 0)) {
      const double t = da / (da - db);
      out.push(in.u[i] + t * (in.u[j] - in.u[i]), in.v[i] + t * (in.v[j] - in.v[i]));
    }
  }
  return out;
}

}  // namespace

Polygon2 clip_to_image(const Polygon2& poly, double width, double height) {
  Polygon2 p = clip_pass(poly, 0, 0.0, -1.0);
  p = clip_pass(p, 0, width, 1.0);
  p = clip_pass(p, 1, 0.0, -1.0);
  return clip_pass(p, 1, height, 1.0);
}

AreaCentroid area_centroid(const Polygon2& poly) {
  AreaCentroid r;
  if (poly.n < 3) return r;
  double a2 = 0, cu = 0, cv = 0;
  for (int i = 0; i < poly.n; ++i) {
    const int j = (i + 1) % poly.n;
    const double cross = poly.u[i] * poly.v[j] - poly.u[j] * poly.v[i];
    a2 += cross;
    cu += (poly.u[i] + poly.u[j]) * cross;
    cv += (poly.v[i] + poly.v[j]) * cross;
  }
  if (std::abs(a2) < 1e-12) return r;
  r.area = 0.5 * std::abs(a2);
  r.u = cu / (3.0 * a2);
  r.v = cv / (3.0 * a2);
  return r;
}

}  // namespace cvarl::vision
