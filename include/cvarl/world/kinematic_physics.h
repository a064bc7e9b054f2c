// The fast computer-simulation world of the paper: car-like robots with
// 4-wheel opposite-phase steering, a ball rolling with constant
// deceleration, walls all round, a goal mouth with a net box behind it.
// Kinematic, not dynamic: robots follow their commands (rate-limited) and
// are only pushed back out of walls and each other; the ball bounces off
// walls and robots and is kicked by a robot's front bumper.
// docs/world.md describes every rule and its reason.
#pragma once

#include <array>
#include <vector>

#include "cvarl/world/corner_fillets.h"
#include "cvarl/world/physics.h"
#include "cvarl/world/robot_body.h"
#include "cvarl/world/spec.h"

namespace cvarl::world {

class KinematicPhysics final : public Physics {
 public:
  explicit KinematicPhysics(WorldSpec spec);
  void reset(const WorldState& initial, std::uint64_t seed) override;
  void step(std::span<const Action> actions) override;
  const WorldState& state() const override { return state_; }

 private:
  void substep(std::span<const Action> actions, double dt);
  void drive_robot(int i, const Action& a, double dt);
  bool separate_robots();  // true if any two robots overlapped
  void keep_robot_in_field(int i);
  void roll_ball(double dt);
  void ball_robot_contact(int i);
  void ball_walls();
  BodyBox box(int i) const;  // robot i's body from the cached heading trig

  WorldSpec spec_;
  WorldState state_;
  std::vector<double> tan_steer_;  // cache of tan(steer) per robot
  std::vector<double> cached_steer_;
  std::vector<double> yaw_rate_;  // this substep's yaw rate per robot, rad/s
  // Per robot, the body's circumradius (half its diagonal) plus a margin far
  // above rounding: contact tests skip pairs farther apart than the sum.
  std::vector<double> reach_;
  std::vector<double> cos_, sin_;  // cos and sin of each robot's heading
  bool filleted_ = false;          // [world.field] corner_fillet > 0
  std::vector<CornerFillet> fillets_;
};

}  // namespace cvarl::world
