#include "cvarl/env/referee.h"

#include <cmath>

#include "cvarl/world/goal_geometry.h"
#include "cvarl/world/robot_body.h"

namespace cvarl::env {

using world::Role;

void Referee::reset(const world::WorldState& initial) {
  last_touch_ = -1;
  pass_pending_ = false;
  wall_since_touch_ = false;
  in_contact_ = initial.contacts.robot_robot;
}

bool Referee::within_reach(const world::WorldState& state, int robot) const {
  const world::BodyBox box = world::body_box(spec_->robots[robot], state.robots[robot].pose);
  const world::ClosestPoint q = world::closest_point(box, state.ball.x, state.ball.y);
  if (q.inside) return true;
  const double reach = spec_->ball.radius + spec_->referee.pass_reach;
  return std::hypot(state.ball.x - q.x, state.ball.y - q.y) <= reach;
}

bool Referee::in_front_of(const world::WorldState& state, int robot) const {
  const world::Pose& p = state.robots[robot].pose;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  const double cam_x = p.x + spec_->camera.forward * c;
  const double cam_y = p.y + spec_->camera.forward * s;
  const double dx = state.ball.x - cam_x, dy = state.ball.y - cam_y;
  const double ahead = dx * c + dy * s, left = -dx * s + dy * c;
  return std::abs(std::atan2(left, ahead)) <= 0.5 * spec_->camera.hfov;
}

Judgement Referee::judge(const world::WorldState& state, std::span<RobotReward> rewards) {
  Judgement j;
  const world::WorldSpec& s = *spec_;
  const int n = static_cast<int>(s.robots.size());
  const world::Contacts& c = state.contacts;

  // Pass: a shooter touches the ball, or the ball comes within reach of a
  // shooter, while the last touch was a passer's not yet credited.
  // Clean: the ball's centre in front of that shooter's camera, and no wall
  // touched since the passer's touch.
  const int toucher = c.ball_touched_by;
  int credited = -1, receiver = -1;
  bool off_wall = false;
  if (toucher >= 0) {
    if (s.robots[toucher].role == Role::Shooter && pass_pending_) {
      credited = last_touch_;
      receiver = toucher;
      // The shooter's touch ends the step's wall record after a touch; any
      // wall in this step came after the passer's touch.
      off_wall = wall_since_touch_ || c.ball_hit_wall;
    }
    last_touch_ = toucher;
    pass_pending_ = s.robots[toucher].role == Role::Passer;
    wall_since_touch_ = c.ball_wall_after_touch;
  } else if (c.ball_wall_after_touch) {
    wall_since_touch_ = true;
  }
  if (credited < 0 && pass_pending_) {
    for (int i = 0; i < n; ++i) {
      if (s.robots[i].role == Role::Shooter && within_reach(state, i)) {
        credited = last_touch_;
        receiver = i;
        off_wall = wall_since_touch_;
        pass_pending_ = false;
        break;
      }
    }
  }
  if (credited >= 0) {
    j.events.pass = true;
    j.events.clean_pass = !off_wall && in_front_of(state, receiver);
    rewards[credited].task += s.rewards.pass;
  }

  // Collision: the rising edge of robot-robot contact.
  j.events.collision = c.robot_robot && !in_contact_;
  in_contact_ = c.robot_robot;
  if (j.events.collision)
    for (int i = 0; i < n; ++i) rewards[i].collision += s.rewards.collision;

  // Goal.
  j.events.goal = c.ball_in_goal || world::ball_in_goal(s, state.ball);
  if (j.events.goal) {
    for (int i = 0; i < n; ++i) {
      if (s.robots[i].role == Role::Shooter) rewards[i].task += s.rewards.goal;
      if (s.robots[i].role == Role::Goalkeeper) rewards[i].task -= s.rewards.goal;
    }
  }
  j.terminated = j.events.goal;
  j.truncated = !j.terminated && state.step >= s.step_limit;
  return j;
}

}  // namespace cvarl::env
