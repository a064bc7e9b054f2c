// The soccer field as a MuJoCo MJCF document, generated from the same
// WorldSpec as the simulation so that every dimension matches (docs/real.md
// describes the model; assets/field_example.xml is an annotated output).
//
// Naming (used by world/mujoco_model.h to find the pieces again):
//   floor, wall_*, goal_panel (visual-only yellow rectangle in the wall plane
//   x = +length/2), goal_* (the net box behind it), ball (free joint),
//   r<i> (robot i's chassis: slide joints r<i>_x, r<i>_y, r<i>_z and hinge
//   r<i>_yaw), r<i>_body, r<i>_marker_front, r<i>_marker_back,
//   r<i>_steer_<w> / r<i>_roll_<w> for wheels w in fl, fr, rl, rr, actuators
//   r<i>_steer_<w> (position) and r<i>_drive_<w> (velocity), camera r<i>_cam
//   (as mounted on robot i: RealSpec::camera(); its one user value is the
//   lens offset, which MJCF cannot express and the renderer applies).
#pragma once

#include <string>

#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"

namespace cvarl::world {

// Geometry of the robot model that the spec leaves open (shared with tests).
// The robot is robot.height tall: the chassis box up to height -
// kMarkerHeight, the two marker blocks on top of it.
inline constexpr double kMarkerHeight = 0.06;   // marker blocks on top, m
inline constexpr double kWheelRadius = 0.05;    // sphere wheels, m
inline constexpr double kWallThickness = 0.05;  // m, outside the field

// Wheel order everywhere: front-left, front-right, rear-left, rear-right.
inline constexpr const char* kWheelNames[4] = {"fl", "fr", "rl", "rr"};

// "r<i>", the prefix of every name of robot i.
inline std::string robot_prefix(int i) {
  std::string p(1, 'r');
  p.append(std::to_string(i));
  return p;
}

// The whole MJCF document. Render size, lighting and each robot's camera
// mount (tilt, height, hfov, roll, lens offset) come from `real`.
std::string field_mjcf(const WorldSpec& spec, const RealSpec& real);

// MuJoCo rolling-friction coefficient (m) that makes a solid ball of radius
// r decelerate at `deceleration` m/s^2 when rolling: a = 5/7 * mu_r * g / r.
double rolling_friction_for(double deceleration, double radius);

// Vertical field of view in degrees for a horizontal one (rad) and an aspect.
double fovy_degrees(double hfov, int width, int height);

}  // namespace cvarl::world
