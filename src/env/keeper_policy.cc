#include "cvarl/env/keeper_policy.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cvarl/world/goal_geometry.h"

namespace cvarl::env {

namespace {

// Within this of its target point the keeper stops (m).
constexpr double kDeadband = 0.04;
// Off the line by this much (m) the keeper aims back at it at 45 degrees.
constexpr double kLineGain = 1.0 / 0.15;
// The steering acts when the wanted direction is this far off the motion (rad).
constexpr double kSteerBand = 0.08;

}  // namespace

world::Action KeeperPolicy::act(const world::WorldState& state, int robot) const {
  const world::WorldSpec& s = *spec_;
  const world::RobotSpec& rs = s.robots[static_cast<size_t>(robot)];
  const world::Pose& p = state.robots[static_cast<size_t>(robot)].pose;
  const double line_x = world::keeper_line_x(s);
  // The mouth's points the keeper's body can reach while covering it.
  const double reach = std::max(0.0, 0.5 * s.goal.width - 0.5 * rs.length);
  const double target_y = std::clamp(state.ball.y, -reach, reach);
  const double dy = target_y - p.y, dx = line_x - p.x;
  // At its point (a car-like body cannot step sideways back onto the line).
  if (std::abs(dy) < kDeadband) return world::kActions[0];
  // The direction to move in: along the line towards the target, turned
  // back towards the line in proportion to the drift off it.
  const double along = dy > 0 ? 1.0 : -1.0;
  const double wanted = std::atan2(along, std::clamp(dx * kLineGain, -1.0, 1.0));
  const double ahead = world::wrap_angle(wanted - p.theta);
  const bool forward = std::abs(ahead) <= 0.5 * std::numbers::pi;
  // Forward, a left steer turns the motion left; backward, it turns it right.
  const double off = forward ? ahead : world::wrap_angle(ahead - std::numbers::pi);
  if (forward) {
    if (off > kSteerBand) return world::kActions[2];
    if (off < -kSteerBand) return world::kActions[3];
    return world::kActions[1];
  }
  if (off > kSteerBand) return world::kActions[6];
  if (off < -kSteerBand) return world::kActions[5];
  return world::kActions[4];
}

void KeeperPolicy::act_goalkeepers(const world::WorldState& state,
                                   std::span<world::Action> actions) const {
  for (size_t i = 0; i < actions.size() && i < spec_->robots.size(); ++i) {
    if (spec_->robots[i].role == world::Role::Goalkeeper)
      actions[i] = act(state, static_cast<int>(i));
  }
}

}  // namespace cvarl::env
