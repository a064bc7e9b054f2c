// The rules of the game, shared by the kinematic and the MuJoCo worlds: a
// pure function of consecutive WorldStates and their Contacts (docs/world.md,
// "Referee").
//   goal      the ball's centre reached x >= length/2 - radius inside the
//             mouth (or the world reported contacts.ball_in_goal);
//             reward rewards.goal to every shooter.
//   pass      the ball was last touched by a passer and then touches a
//             shooter or its centre comes within radius + referee.pass_reach
//             of a shooter's body; once per passer touch; reward
//             rewards.pass to that passer.
//   collision two robots are in contact in this step and were not in the
//             previous one (one event per contact episode); reward
//             rewards.collision to every robot.
// The field has walls all round: they bounce the ball and play goes on, so
// terminated = goal; truncated = step limit reached without one.
#pragma once

#include <span>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::env {

struct Judgement {
  world::Events events;
  bool terminated = false;
  bool truncated = false;
};

class Referee {
 public:
  explicit Referee(const world::WorldSpec& spec) : spec_(&spec) {}
  void reset(const world::WorldState& initial);
  // Judges the step that ended in `state`; adds this step's rewards to
  // `rewards` (one per robot, zeroed by the caller).
  Judgement judge(const world::WorldState& state, std::span<double> rewards);
  // The robot that touched the ball last since reset, or -1.
  int last_touch() const { return last_touch_; }

 private:
  bool within_reach(const world::WorldState& state, int robot) const;

  const world::WorldSpec* spec_;
  int last_touch_ = -1;
  bool pass_pending_ = false;  // last touch by a passer, not yet credited
  bool in_contact_ = false;    // robots touching at the previous step
};

}  // namespace cvarl::env
