// A two-robot world (passer 0, shooter 1) with the spec's default geometry,
// shared by the rendered-camera tests.
#pragma once

#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::testing {

inline world::WorldSpec two_robot_spec() {
  world::WorldSpec spec;
  world::RobotSpec passer;
  passer.name = "passer";
  passer.role = world::Role::Passer;
  passer.colour = {0.1, 0.3, 0.9};
  world::RobotSpec shooter = passer;
  shooter.name = "shooter";
  shooter.role = world::Role::Shooter;
  shooter.colour = {0.55, 0.15, 0.95};  // violet: another body hue than the passer
  spec.robots = {passer, shooter};
  return spec;
}

inline world::WorldState state_with(world::Pose r0, world::Pose r1, double bx, double by) {
  world::WorldState s;
  s.robots.resize(2);
  s.robots[0].pose = r0;
  s.robots[1].pose = r1;
  s.ball.x = bx;
  s.ball.y = by;
  return s;
}

}  // namespace cvarl::testing
