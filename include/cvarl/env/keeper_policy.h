// The scripted goalkeeper: it guards the goal mouth on a line just in front
// of it (world::keeper_line_x, world/goal_geometry.h), facing along the line,
// and drives towards the point of the mouth nearest the ball's y, at its
// robot's own top speed ([[world.robots]] top_speed: the environment's
// complexity; 0 makes a keeper that stands). Steering corrects the drift
// off the line. It reads the world's true state, not a camera: a scripted
// opponent, as in the environmental-complexity experiments that follow
// the paper.
#pragma once

#include <span>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::env {

class KeeperPolicy {
 public:
  explicit KeeperPolicy(const world::WorldSpec& spec) : spec_(&spec) {}
  // The action of robot `robot` (a goalkeeper) in `state`.
  world::Action act(const world::WorldState& state, int robot) const;
  // Replaces the action of every goalkeeper in `actions` (one per robot)
  // by the policy's; the other robots' are left as they are.
  void act_goalkeepers(const world::WorldState& state, std::span<world::Action> actions) const;

 private:
  const world::WorldSpec* spec_;
};

}  // namespace cvarl::env
