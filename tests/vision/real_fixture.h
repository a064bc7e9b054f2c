// A two-robot world (passer 0, shooter 1) with the spec's default geometry,
// shared by the rendered-camera and MuJoCo tests, and the real world
// without its configured gap.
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

// The real world without the gap that paper.toml's [real] (RealSpec's
// defaults) configures: identical motors without latency, jitter or stall
// reflex, the simulation's ball, every camera mounted as [world.camera]
// says, nominal lights and no pixel noise. A test of one part of the real
// world starts from it and sets that part, so that the others do not blur
// what it measures.
inline world::RealSpec neutral_real() {
  world::RealSpec r;
  r.motor_gain.clear();
  r.steer_offset.clear();
  r.latency_steps = 0;
  r.motor_noise = 0.0;
  r.stall_steps = 0;
  r.camera_tilt.clear();
  r.camera_height.clear();
  r.camera_hfov.clear();
  r.camera_roll.clear();
  r.camera_lens_offset.clear();
  r.ball_deceleration = -1.0;
  r.kick_speed = -1.0;
  r.restitution = -1.0;
  r.headlight = 1.0;
  r.ambient = 1.0;
  r.top_light = 1.0;
  r.pixel_noise = 0.0;
  return r;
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
