// Where the goal is, as plain functions of the spec, shared by the worlds,
// the cameras and the referee (docs/world.md, "Field").
//
// The goal mouth is the rectangle in the wall plane x = +length/2 spanning
// |y| < goal.width/2, 0 <= z <= goal.height. Behind it the kinematic world
// has a net box goal.depth deep, so a ball that entered stays in.
#pragma once

#include <array>
#include <cmath>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::world {

inline double goal_line_x(const WorldSpec& spec) { return 0.5 * spec.field.length; }

// The goalkeeper's line, this far in front of the goal-line wall (m): where
// the scripted keeper guards (env/keeper_policy.h) and the scenes start it.
inline constexpr double kKeeperLineOffset = 0.3;
inline double keeper_line_x(const WorldSpec& spec) { return goal_line_x(spec) - kKeeperLineOffset; }

// The goal: the ball's centre has reached x >= length/2 - radius inside the mouth.
inline bool ball_in_goal(const WorldSpec& spec, const BallState& ball) {
  return ball.x >= goal_line_x(spec) - spec.ball.radius && std::abs(ball.y) < 0.5 * spec.goal.width;
}

// The four mouth corners as seen from the field (looking along +x, +y is
// left): bottom-left, top-left, top-right, bottom-right; each {x, y, z}.
inline std::array<std::array<double, 3>, 4> goal_corners(const WorldSpec& spec) {
  const double x = goal_line_x(spec);
  const double hw = 0.5 * spec.goal.width;
  const double h = spec.goal.height;
  return {{{x, hw, 0.0}, {x, hw, h}, {x, -hw, h}, {x, -hw, 0.0}}};
}

}  // namespace cvarl::world
