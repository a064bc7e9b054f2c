// The rules of the game, shared by the kinematic and the MuJoCo worlds: a
// pure function of consecutive WorldStates and their Contacts (docs/world.md,
// "Referee").
//   goal      the ball's centre reached x >= length/2 - radius inside the
//             mouth (or the world reported contacts.ball_in_goal);
//             reward rewards.goal to every shooter, -rewards.goal to
//             every goalkeeper.
//   pass      the ball was last touched by a passer and then touches a
//             shooter or its centre comes within radius + referee.pass_reach
//             of a shooter's body; once per passer touch; reward
//             rewards.pass to that passer.
//   clean pass a pass whose ball reached the shooter from in front, off no
//             wall: at the step the pass is credited the ball's centre is
//             inside the shooter's horizontal field of view (camera.hfov
//             about its heading, from the camera's mount point
//             camera.forward ahead of the body centre; the spec's nominal
//             camera in both worlds), and between the passer's last touch
//             and that step the ball touched no wall, corner fillet or the
//             goal's net box (contacts.ball_wall_after_touch, and in the
//             crediting step contacts.ball_hit_wall). Counted beside the
//             pass; it changes no reward.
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

// One robot's reward of a step, split by origin so that each of its
// learning modules can take its own part: task (the goal, a shooter's; the
// pass, the credited passer's) and collision (everyone's).
struct RobotReward {
  double task = 0;
  double collision = 0;
  double total() const { return task + collision; }
};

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
  Judgement judge(const world::WorldState& state, std::span<RobotReward> rewards);
  // The robot that touched the ball last since reset, or -1.
  int last_touch() const { return last_touch_; }

 private:
  bool within_reach(const world::WorldState& state, int robot) const;
  // The ball's centre lies inside robot `robot`'s camera's horizontal field of view.
  bool in_front_of(const world::WorldState& state, int robot) const;

  const world::WorldSpec* spec_;
  int last_touch_ = -1;
  bool pass_pending_ = false;      // last touch by a passer, not yet credited
  bool wall_since_touch_ = false;  // the ball touched a wall since that touch
  bool in_contact_ = false;        // robots touching at the previous step
};

}  // namespace cvarl::env
