// Beyond the paper: a robot that can feel when it is blocked.
//
// MuJoCo's robots stall against a wall they drive into steeply (their
// wheels do not slip sideways; docs/real.md, sessions 11 and 15), and the
// camera state cannot tell a wall ahead from an empty field: a greedy robot
// whose cell does not change drives on into the wall until the trial ends.
// `[learn] blocked_entry = true` gives every robot one proprioceptive entry
// beside its camera state, as a wheel-encoder check on a real robot would:
// it becomes 1 when the robot has been commanded to drive the same way for
// the last kBlockedPeriods control periods and moves that way slower than
// kBlockedSpeed, and goes back to 0 once the robot has travelled
// kFreeDistance since it was last blocked (odometry: its own speed times
// the control period). A robot's decision holds while its cell stays the
// same, so the entry must stay 1 until the robot is free: one that went
// back to 0 at the first step off the wall had the robot decide again
// after backing off 1 cm (session 18). The simulation's robots stall too
// with `[world.field] wall_stall_angle` > 0, so the agents can learn there
// what to do when blocked (docs/learning.md, "A robot that feels
// blocked").
#pragma once

#include <memory>

#include "cvarl/experiment/state_source.h"

namespace cvarl::experiment {

inline constexpr int kBlockedPeriods = 3;
inline constexpr double kBlockedSpeed = 0.03;  // m/s, along the commanded direction
inline constexpr double kFreeDistance = 0.1;   // m travelled that end a blockage

// The name of the entry's segment; ModularAdapter gives it to the task module.
inline constexpr const char* kSelfTarget = "self";

// `inner`'s state and segments, then one segment "self" of size 1 (no
// visibility entry) holding the blocked entry of robot `robot`, read from
// that robot's own signed speed in the world state (its wheel encoders),
// the actions it committed and the control period (s).
std::unique_ptr<StateSource> with_blocked_entry(std::unique_ptr<StateSource> inner, int robot,
                                                double control_period);

}  // namespace cvarl::experiment
