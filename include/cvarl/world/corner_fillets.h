// The field's corner fillets ([world.field] corner_fillet; docs/world.md,
// "Corner fillets"): each corner of the walled rectangle is cut by a short
// wall at 45 degrees whose legs along the two walls are corner_fillet long,
// so that a ball cannot come to rest wedged into a right angle. Plain
// functions of the spec, shared by both worlds, the start sampler, the top
// view and the config check.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "cvarl/world/robot_body.h"
#include "cvarl/world/spec.h"

namespace cvarl::world {

// A fillet as a half-plane: a point p of the field satisfies
// ux * p.x + uy * p.y <= limit, with (ux, uy) the unit normal pointing out of
// the field, into the corner (sx, sy) = (+-1, +-1). The wall itself is the
// segment of that line centred on (mx, my), half_length either side.
struct CornerFillet {
  int sx = 1, sy = 1;
  double ux = 0, uy = 0;
  double limit = 0;  // m
  double mx = 0, my = 0, half_length = 0;
};

// The four fillets, corner by corner (+x+y, +x-y, -x+y, -x-y): each the
// 45-degree chord between the two points corner_fillet from the corner;
// meaningful only when field.corner_fillet > 0.
inline std::vector<CornerFillet> corner_fillets(const FieldSpec& f) {
  const double c = f.corner_fillet, hl = 0.5 * f.length, hw = 0.5 * f.width;
  const double r = 1.0 / std::sqrt(2.0);
  const double limit = (hl + hw - c) * r;
  std::vector<CornerFillet> out;
  out.reserve(4);
  for (int sx : {1, -1}) {
    for (int sy : {1, -1}) {
      out.push_back({sx, sy, sx * r, sy * r, limit, sx * (hl - 0.5 * c), sy * (hw - 0.5 * c),
                     c / std::sqrt(2.0)});
    }
  }
  return out;
}

// The corner (sx, sy)'s fillet from its point on the side wall
// (y = sy * width/2) to its point on the end wall.
inline std::array<std::array<double, 2>, 2> fillet_outline(double length, double width,
                                                           double fillet, int sx, int sy) {
  const double hl = 0.5 * length, hw = 0.5 * width, c = fillet;
  return {{{sx * (hl - c), sy * hw}, {sx * hl, sy * (hw - c)}}};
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
