// The "real" environment's physics: the field of world/mujoco_mjcf.h
// stepped by MuJoCo 2.2 with contact dynamics, sphere wheels with friction,
// 4-wheel opposite-phase steering and the actuation gap of RealSpec (motor
// gains, steering offsets, latency, motor noise). Deterministic: the same
// reset (state, seed) and actions give bit-identical states.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <span>
#include <vector>

#include "cvarl/world/mujoco_model.h"
#include "cvarl/world/physics.h"
#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"

namespace cvarl::world {

// A robot stalls (RealSpec::stall_steps) while it moves slower than this, m/s.
inline constexpr double kStallSpeed = 0.02;

class MujocoPhysics : public Physics {
 public:
  // Throws RunError if the generated model does not compile.
  MujocoPhysics(WorldSpec spec, RealSpec real);

  void reset(const WorldState& initial, std::uint64_t seed) override;
  void step(std::span<const Action> actions) override;
  const WorldState& state() const override { return state_; }

  // MuJoCo steps per control period: round(control_period / real.timestep).
  int substeps() const { return substeps_; }
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  const FieldIndex& index() const { return index_; }
  const RealSpec& real_spec() const { return real_; }

 private:
  void stall_reflex(std::span<const Action> applied);
  void apply_commands(double dt);
  void scan_contacts();
  void read_state();
  bool kick(int robot, const mjContact& contact);
  void bounce(int other, const mjContact& contact);
  void roll_ball_without_slipping();

  WorldSpec spec_;
  RealSpec real_;
  MjModelPtr model_;
  MjDataPtr data_;
  FieldIndex index_;
  int substeps_ = 1;
  std::mt19937_64 rng_;
  std::deque<std::vector<Action>> pending_;          // actions waiting out the latency
  std::vector<double> target_speed_, target_steer_;  // of the applied action
  std::vector<double> cmd_speed_, cmd_steer_;        // rate-limited commands
  std::vector<char> touching_, touched_this_step_;   // ball contact, for the kicker
  // The stall reflex: periods stalled so far, periods of backing off left,
  // and the backing off's speed and steering targets.
  std::vector<int> stalled_, backoff_left_;
  std::vector<double> backoff_speed_, backoff_steer_;
  double kick_speed_ = 0;
  // The bounce: the ball's velocity before the current MuJoCo step, and the
  // geoms it touched in the previous / the current step (by geom id).
  double restitution_ = 0;
  double ball_v_before_[2] = {0, 0};
  std::vector<char> ball_touch_prev_, ball_touch_now_;
  WorldState state_;
};

}  // namespace cvarl::world
