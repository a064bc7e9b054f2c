#include "cvarl/world/robot_body.h"

#include <algorithm>
#include <limits>

namespace cvarl::world {

Penetration box_penetration(const BodyBox& a, const BodyBox& b) {
  const double axes[4][2] = {{a.c, a.s}, {-a.s, a.c}, {b.c, b.s}, {-b.s, b.c}};
  const double dx = b.cx - a.cx;
  const double dy = b.cy - a.cy;
  Penetration best;
  best.depth = std::numeric_limits<double>::infinity();
  for (const auto& ax : axes) {
    const double nx = ax[0];
    const double ny = ax[1];
    const double ra = a.half_length * std::abs(nx * a.c + ny * a.s) +
                      a.half_width * std::abs(-nx * a.s + ny * a.c);
    const double rb = b.half_length * std::abs(nx * b.c + ny * b.s) +
                      b.half_width * std::abs(-nx * b.s + ny * b.c);
    const double d = dx * nx + dy * ny;
    const double overlap = ra + rb - std::abs(d);
    if (overlap <= 0) return Penetration{};
    if (overlap < best.depth) {
      const double sign = d >= 0 ? 1.0 : -1.0;
      best = {true, sign * nx, sign * ny, overlap};
    }
  }
  return best;
}

ClosestPoint closest_point(const BodyBox& b, double px, double py) {
  const double dx = px - b.cx;
  const double dy = py - b.cy;
  const double lx = dx * b.c + dy * b.s;
  const double ly = -dx * b.s + dy * b.c;
  ClosestPoint out;
  out.local_x = std::clamp(lx, -b.half_length, b.half_length);
  out.local_y = std::clamp(ly, -b.half_width, b.half_width);
  out.inside = std::abs(lx) < b.half_length && std::abs(ly) < b.half_width;
  out.x = b.cx + out.local_x * b.c - out.local_y * b.s;
  out.y = b.cy + out.local_x * b.s + out.local_y * b.c;
  return out;
}

bool segment_hits_body(const BodyBox& b, double height, const double p0[3], const double p1[3]) {
  // Slab test in the body frame: x along the heading, y left, z up.
  const double ox = p0[0] - b.cx;
  const double oy = p0[1] - b.cy;
  const double wx = p1[0] - p0[0];
  const double wy = p1[1] - p0[1];
  const double origin[3] = {ox * b.c + oy * b.s, -ox * b.s + oy * b.c, p0[2]};
  const double dir[3] = {wx * b.c + wy * b.s, -wx * b.s + wy * b.c, p1[2] - p0[2]};
  const double lo[3] = {-b.half_length, -b.half_width, 0.0};
  const double hi[3] = {b.half_length, b.half_width, height};
  double t0 = 0.0;
  double t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dir[k]) < 1e-12) {
      if (origin[k] < lo[k] || origin[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - origin[k]) / dir[k];
    double tb = (hi[k] - origin[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace cvarl::world
