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
  // [world.variation]: each reset while on draws the trial's ball values,
  // motor gains, steering offsets and latency from its seed (mixed, so the
  // draws share no stream with the caller's); off restores the spec's.
  void set_varied(bool on) override { varied_ = on && spec_.variation.any(); }

 private:
  void vary(std::uint64_t seed);  // this trial's values (nominal when not varied_)
  void substep(std::span<const Action> actions, double dt);
  void drive_robot(int i, const Action& a, double dt);
  bool separate_robots();  // true if any two robots overlapped
  void keep_robot_in_field(int i);
  // [world.field] wall_stall_angle; the pose and heading cos/sin before the substep.
  void stall_at_walls(int i, const Pose& before, double c0, double s0);
  void roll_ball(double dt);
  void ball_robot_contact(int i);
  void ball_walls();
  // [world.ball] solid: a robot that still overlaps the ball after the
  // ball's contacts and walls moves out of it and stalls against it.
  void hold_robot_off_ball(int i);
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
  double stall_cos_ = 2.0;         // cos(wall_stall_angle); > 1: never stalls
  bool filleted_ = false;          // [world.field] corner_fillet > 0
  std::vector<CornerFillet> fillets_;
  // [world.variation]
  BallSpec nominal_ball_;
  bool varied_ = false;            // set_varied
  bool trial_varied_ = false;      // varied_ at the last reset
  std::vector<double> gain_;       // per robot, wheel-speed gain of this trial
  std::vector<double> steer_off_;  // per robot, front steering offset, rad
  int latency_ = 0;                // this trial's actuation latency, control periods
  std::vector<Action> lag_ring_;   // latency_ x robots commands not yet applied
  std::vector<Action> applied_;    // the commands applied this step
  size_t lag_head_ = 0;
  // [world.ball] solid: per robot, whether it touched the ball during the
  // last control step (its kicker is disarmed) and during this one.
  std::vector<char> touching_, touched_;
};

}  // namespace cvarl::world
