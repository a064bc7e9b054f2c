// The field's corner fillets ([world.field] corner_fillet; docs/world.md,
// "Corner fillets"): each corner of the walled rectangle is cut by a short
// wall at 45 degrees whose legs along the two walls are corner_fillet long,
// so that a ball cannot come to rest wedged into a right angle. Plain
// functions of the spec, shared by both worlds, the start sampler and the
// config check.
#pragma once

#include <array>
#include <cmath>

#include "cvarl/world/robot_body.h"
#include "cvarl/world/spec.h"

namespace cvarl::world {

// One fillet as a half-plane: a point p of the field satisfies
// ux * p.x + uy * p.y <= limit, with (ux, uy) the unit normal pointing out of
// the field, into the corner (sx, sy) = (+-1, +-1).
struct CornerFillet {
  int sx = 1, sy = 1;
  double ux = 0, uy = 0;
  double limit = 0;  // m
};

// The four fillets (corners +x+y, +x-y, -x+y, -x-y); meaningful only when
// field.corner_fillet > 0.
inline std::array<CornerFillet, 4> corner_fillets(const FieldSpec& f) {
  const double r = 1.0 / std::sqrt(2.0);
  const double limit = (0.5 * f.length + 0.5 * f.width - f.corner_fillet) * r;
  std::array<CornerFillet, 4> out;
  int k = 0;
  for (int sx : {1, -1}) {
    for (int sy : {1, -1}) out[k++] = {sx, sy, sx * r, sy * r, limit};
  }
  return out;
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
