// A robot's body as the worlds and the cameras see it: an oriented
// rectangle (length x width) centred on the robot's pose, extruded to
// `height`. Also the separating-axis overlap test the kinematic world uses
// to keep robots from passing through each other.
#pragma once

#include <cmath>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::world {

struct BodyBox {
  double cx = 0, cy = 0;   // centre, m
  double c = 1, s = 0;     // cos and sin of the heading
  double half_length = 0;  // along the heading
  double half_width = 0;
};

inline BodyBox body_box(const RobotSpec& spec, const Pose& pose) {
  return {pose.x,          pose.y, std::cos(pose.theta), std::sin(pose.theta), 0.5 * spec.length,
          0.5 * spec.width};
}

// Half extents of the box's axis-aligned bounding box.
inline double extent_x(const BodyBox& b) {
  return b.half_length * std::abs(b.c) + b.half_width * std::abs(b.s);
}
inline double extent_y(const BodyBox& b) {
  return b.half_length * std::abs(b.s) + b.half_width * std::abs(b.c);
}

struct Penetration {
  bool hit = false;
  double nx = 0, ny = 0;  // unit normal pointing from box a to box b
  double depth = 0;       // overlap along the normal, m
};

// Minimum-translation overlap of two boxes by the separating-axis theorem.
Penetration box_penetration(const BodyBox& a, const BodyBox& b);

// Closest point of the box (its footprint) to (px, py) and whether (px, py)
// lies inside it.
struct ClosestPoint {
  double x = 0, y = 0;              // world coordinates of the closest point, m
  double local_x = 0, local_y = 0;  // the same point in the body frame
  bool inside = false;
};
ClosestPoint closest_point(const BodyBox& b, double px, double py);

// Whether the segment p0 -> p1 (3-D) passes through the body box extruded
// from the floor to `height`. Used by the cameras for occlusion.
bool segment_hits_body(const BodyBox& b, double height, const double p0[3], const double p1[3]);

}  // namespace cvarl::world
