// The field's corner fillets ([world.field] corner_fillet; docs/world.md,
// "Corner fillets"): each corner of the walled rectangle is cut by a short
// wall at 45 degrees whose legs along the two walls are corner_fillet long
// (or by corner_segments chords of a quarter circle), so that a ball cannot
// come to rest wedged into a right angle. Plain functions of the spec,
// shared by both worlds, the start sampler, the top view and the config
// check.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "cvarl/world/robot_body.h"
#include "cvarl/world/spec.h"

namespace cvarl::world {

// One face of a fillet as a half-plane: a point p of the field satisfies
// ux * p.x + uy * p.y <= limit, with (ux, uy) the unit normal pointing out of
// the field, into the corner (sx, sy) = (+-1, +-1). The face itself is the
// segment of that line centred on (mx, my), half_length either side.
struct CornerFillet {
  int sx = 1, sy = 1;
  double ux = 0, uy = 0;
  double limit = 0;  // m
  double mx = 0, my = 0, half_length = 0;
  int segment = 0;  // 0 .. field.corner_segments - 1, from the end wall to the side wall
};

// The fillets' faces, corner by corner (+x+y, +x-y, -x+y, -x-y), each
// corner's field.corner_segments faces from its end wall (x = +-length/2)
// to its side wall; meaningful only when field.corner_fillet > 0. One
// segment: the 45-degree chord between the two points corner_fillet from
// the corner. More: the chords of the quarter circle of radius
// corner_fillet tangent to both walls at those points, so that the field
// stays convex and the faces meet at 180 - 90 / segments degrees (the
// walls at 180 - 45 / segments) instead of 135.
inline std::vector<CornerFillet> corner_fillets(const FieldSpec& f) {
  const double c = f.corner_fillet, hl = 0.5 * f.length, hw = 0.5 * f.width;
  std::vector<CornerFillet> out;
  const int k = std::max(1, f.corner_segments);
  out.reserve(static_cast<size_t>(4 * k));
  if (k == 1) {
    // Session 24's expressions, kept so that its runs reproduce bit for bit
    // (the general chord formula below rounds differently).
    const double r = 1.0 / std::sqrt(2.0);
    const double limit = (hl + hw - c) * r;
    for (int sx : {1, -1}) {
      for (int sy : {1, -1}) {
        out.push_back({sx, sy, sx * r, sy * r, limit, sx * (hl - 0.5 * c), sy * (hw - 0.5 * c),
                       c / std::sqrt(2.0), 0});
      }
    }
    return out;
  }
  const double step = 0.5 * std::numbers::pi / k;
  for (int sx : {1, -1}) {
    for (int sy : {1, -1}) {
      const double ox = sx * (hl - c), oy = sy * (hw - c);  // the arc's centre
      for (int j = 0; j < k; ++j) {
        const double a = (j + 0.5) * step;
        const double ux = sx * std::cos(a), uy = sy * std::sin(a);
        const double d = c * std::cos(0.5 * step);  // the chord's distance from the centre
        out.push_back({sx, sy, ux, uy, ux * ox + uy * oy + d, ox + ux * d, oy + uy * d,
                       c * std::sin(0.5 * step), j});
      }
    }
  }
  return out;
}

// The corner (sx, sy)'s fillet outline from its point on the side wall
// (y = sy * width/2) along the arc to its point on the end wall: the
// segments' vertices, segments + 1 of them.
inline std::vector<std::array<double, 2>> fillet_outline(double length, double width, double fillet,
                                                         int segments, int sx, int sy) {
  const double hl = 0.5 * length, hw = 0.5 * width, c = fillet;
  const int k = std::max(1, segments);
  std::vector<std::array<double, 2>> v{{sx * (hl - c), sy * hw}};
  for (int j = k - 1; j >= 1; --j) {
    const double a = j * 0.5 * std::numbers::pi / k;
    v.push_back({sx * (hl - c + c * std::cos(a)), sy * (hw - c + c * std::sin(a))});
  }
  v.push_back({sx * hl, sy * (hw - c)});
  return v;
}

// How far a disc of radius `rad` centred on (x, y) reaches past the fillet's
// line (> 0: it overlaps the fillet).
inline double fillet_depth(const CornerFillet& c, double x, double y, double rad) {
  return c.ux * x + c.uy * y + rad - c.limit;
}

// How far a robot's body reaches past the fillet's line: its centre's
// distance along the normal plus the box's half extent along it.
inline double fillet_depth(const CornerFillet& c, const BodyBox& b) {
  const double along = std::abs(c.ux * b.c + c.uy * b.s);
  const double across = std::abs(-c.ux * b.s + c.uy * b.c);
  return c.ux * b.cx + c.uy * b.cy + b.half_length * along + b.half_width * across - c.limit;
}

}  // namespace cvarl::world
