#include "cvarl/world/mujoco_physics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cvarl/core/error.h"
#include "cvarl/world/mujoco_mjcf.h"

namespace cvarl::world {
namespace {

double approach(double value, double target, double max_change) {
  return value + std::clamp(target - value, -max_change, max_change);
}

// Robot-frame position of wheel k (front-left, front-right, rear-left, rear-right).
void wheel_position(const RobotSpec& r, int k, double& x, double& y) {
  x = (k < 2 ? 1 : -1) * r.wheelbase / 2;
  y = (k % 2 == 0 ? 1 : -1) * (r.width / 2 - kWheelRadius - 0.01);
}

}  // namespace

MujocoPhysics::MujocoPhysics(WorldSpec spec, RealSpec real)
    : spec_(std::move(spec)), real_(std::move(real)) {
  model_ = compile_mjcf(field_mjcf(spec_, real_));
  data_ = MjDataPtr(mj_makeData(model_.get()));
  if (!data_) throw RunError("MuJoCo: cannot allocate the simulation data");
  index_ = index_field_model(model_.get(), static_cast<int>(spec_.robots.size()));
  substeps_ = std::max(1, static_cast<int>(std::lround(spec_.control_period / real_.timestep)));
  model_->opt.timestep = spec_.control_period / substeps_;
  const size_t n = spec_.robots.size();
  target_speed_.assign(n, 0.0);
  target_steer_.assign(n, 0.0);
  cmd_speed_.assign(n, 0.0);
  cmd_steer_.assign(n, 0.0);
  state_.robots.resize(n);
  touching_.assign(n, 0);
  touched_this_step_.assign(n, 0);
  stalled_.assign(n, 0);
  backoff_left_.assign(n, 0);
  backoff_speed_.assign(n, 0.0);
  backoff_steer_.assign(n, 0.0);
  const BallSpec ball = real_.ball(spec_.ball);
  kick_speed_ = ball.kick_speed;
  restitution_ = ball.restitution;
  ball_touch_prev_.assign(static_cast<size_t>(model_->ngeom), 0);
  ball_touch_now_.assign(static_cast<size_t>(model_->ngeom), 0);
}

void MujocoPhysics::reset(const WorldState& initial, std::uint64_t seed) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  rng_.seed(seed ^ 0x6d756a6f636f2d31ULL);
  WorldState placed = initial;
  placed.robots.resize(spec_.robots.size());
  place_state(m, d, index_, placed, spec_.ball.radius);
  for (size_t i = 0; i < spec_.robots.size(); ++i) {
    const RobotIndex& r = index_.robots[i];
    const RobotState& s = placed.robots[i];
    d->qvel[r.dof_x] = s.speed * std::cos(s.pose.theta);
    d->qvel[r.dof_y] = s.speed * std::sin(s.pose.theta);
    for (int k = 0; k < 4; ++k) d->qvel[r.dof_roll[k]] = s.speed / kWheelRadius;
    cmd_speed_[i] = target_speed_[i] = s.speed;
    cmd_steer_[i] = target_steer_[i] = s.steer;
  }
  const double br = spec_.ball.radius;
  double* bv = d->qvel + index_.ball_dof;
  bv[0] = placed.ball.vx;
  bv[1] = placed.ball.vy;
  bv[2] = 0;
  bv[3] = -placed.ball.vy / br;  // rolling without slipping
  bv[4] = placed.ball.vx / br;
  bv[5] = 0;
  pending_.clear();
  std::fill(touching_.begin(), touching_.end(), 0);
  std::fill(stalled_.begin(), stalled_.end(), 0);
  std::fill(backoff_left_.begin(), backoff_left_.end(), 0);
  std::fill(ball_touch_prev_.begin(), ball_touch_prev_.end(), 0);
  for (int k = 0; k < real_.latency_steps; ++k) {
    pending_.emplace_back(spec_.robots.size(), Action{});
  }
  mj_forward(m, d);
  state_.step = 0;
  state_.contacts = Contacts{};
  read_state();
}

void MujocoPhysics::step(std::span<const Action> actions) {
  const size_t n = spec_.robots.size();
  std::vector<Action> now(n);
  std::copy_n(actions.begin(), std::min(n, actions.size()), now.begin());
  pending_.push_back(std::move(now));
  const std::vector<Action> applied = std::move(pending_.front());
  pending_.pop_front();
  std::normal_distribution<double> unit(0.0, 1.0);
  for (size_t i = 0; i < n; ++i) {
    const RobotSpec& r = spec_.robots[i];
    const double jitter = real_.motor_noise > 0 ? 1.0 + real_.motor_noise * unit(rng_) : 1.0;
    target_speed_[i] = applied[i].v * r.top_speed * real_.gain(static_cast<int>(i)) * jitter;
    target_steer_[i] = applied[i].phi * r.steer_limit + real_.offset(static_cast<int>(i));
  }
  stall_reflex(applied);
  state_.contacts = Contacts{};
  std::fill(touched_this_step_.begin(), touched_this_step_.end(), 0);
  const double dt = model_->opt.timestep;
  for (int s = 0; s < substeps_; ++s) {
    apply_commands(dt);
    ball_v_before_[0] = data_->qvel[index_.ball_dof];
    ball_v_before_[1] = data_->qvel[index_.ball_dof + 1];
    mj_step(model_.get(), data_.get());
    scan_contacts();
  }
  // The kicker re-arms once a robot has spent a whole step off the ball.
  for (size_t i = 0; i < n; ++i) touching_[i] = touched_this_step_[i];
  ++state_.step;
  read_state();
}

// The stall reflex (RealSpec::stall_steps): a robot backing off follows its
// backing-off targets instead of the applied action; otherwise one whose
// applied action drives (v != 0) while it moved slower than kStallSpeed at
// the end of the last period counts another stalled period, and after
// stall_steps of them backs off from this period on: the other direction at
// half its top speed (its motor gain applies), the mirrored steering, or
// with backoff_turn the full lock that turns its heading towards the field's
// centre: reversing at speed v < 0 with front angle delta turns the heading
// at v tan(delta) / (L/2), so delta takes the sign opposite to the turn
// wanted.
void MujocoPhysics::stall_reflex(std::span<const Action> applied) {
  if (real_.stall_steps <= 0) return;
  for (size_t i = 0; i < spec_.robots.size(); ++i) {
    if (backoff_left_[i] == 0) {
      const bool stalled = applied[i].v != 0 && std::abs(state_.robots[i].speed) < kStallSpeed;
      stalled_[i] = stalled ? stalled_[i] + 1 : 0;
      if (stalled_[i] < real_.stall_steps) continue;
      const RobotSpec& r = spec_.robots[i];
      stalled_[i] = 0;
      backoff_left_[i] = real_.backoff_steps;
      backoff_speed_[i] = -0.5 * applied[i].v * r.top_speed * real_.gain(static_cast<int>(i));
      double steer = -applied[i].phi * r.steer_limit;
      if (real_.backoff_turn) {
        const Pose& p = state_.robots[i].pose;
        const double turn = std::remainder(std::atan2(-p.y, -p.x) - p.theta, 2 * std::numbers::pi);
        const double away = applied[i].v > 0 ? 1.0 : -1.0;  // backing off a forward push reverses
        steer = (turn >= 0 ? -away : away) * r.steer_limit;
      }
      backoff_steer_[i] = steer + real_.offset(static_cast<int>(i));
    }
    target_speed_[i] = backoff_speed_[i];
    target_steer_[i] = backoff_steer_[i];
    backoff_left_[i] -= 1;
  }
}

// Rate-limits speed and steering as the simulation does, then turns the
// centre-line command (speed v, front angle delta, rear -delta) into
// per-wheel steering angles and wheel speeds that share one instantaneous
// centre of rotation, so the wheels do not scrub.
void MujocoPhysics::apply_commands(double dt) {
  mjData* d = data_.get();
  for (size_t i = 0; i < spec_.robots.size(); ++i) {
    const RobotSpec& r = spec_.robots[i];
    const RobotIndex& idx = index_.robots[i];
    cmd_speed_[i] = approach(cmd_speed_[i], target_speed_[i], r.accel * dt);
    cmd_steer_[i] = approach(cmd_steer_[i], target_steer_[i], r.steer_rate * dt);
    const double v = cmd_speed_[i];
    const double k = std::tan(cmd_steer_[i]) / (r.wheelbase / 2);  // yaw rate per unit speed
    for (int w = 0; w < 4; ++w) {
      double x = 0, y = 0;
      wheel_position(r, w, x, y);
      const double along = 1.0 - k * y, across = k * x;
      d->ctrl[idx.act_steer[w]] = std::atan2(across, along);
      d->ctrl[idx.act_drive[w]] = v * std::hypot(along, across) / kWheelRadius;
    }
  }
}

void MujocoPhysics::scan_contacts() {
  const mjData* d = data_.get();
  bool ball_robot = false, ball_wall = false;  // in this substep
  for (int c = 0; c < d->ncon; ++c) {
    const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
    const int r1 = index_.geom_robot[g1], r2 = index_.geom_robot[g2];
    if (r1 >= 0 && r2 >= 0 && r1 != r2) state_.contacts.robot_robot = true;
    const int pressed =
        r1 >= 0 && index_.geom_wall[g2] ? r1 : (r2 >= 0 && index_.geom_wall[g1] ? r2 : -1);
    state_.contacts.robots_at_wall |= robot_bit(pressed);
    const int toucher = g1 == index_.ball_geom ? r2 : (g2 == index_.ball_geom ? r1 : -1);
    const int other = g1 == index_.ball_geom ? g2 : (g2 == index_.ball_geom ? g1 : -1);
    bool kicked = false;
    if (toucher >= 0) {
      ball_robot = true;
      state_.contacts.ball_touched_by = toucher;
      if (!touching_[toucher]) kicked = kick(toucher, d->contact[c]);
      touched_this_step_[toucher] = 1;
    }
    if (other >= 0 && other != index_.floor_geom) {
      if (!kicked && !ball_touch_prev_[static_cast<size_t>(other)]) bounce(other, d->contact[c]);
      ball_touch_now_[static_cast<size_t>(other)] = 1;
      if (index_.geom_wall[static_cast<size_t>(other)]) ball_wall = true;
    }
    if (other >= 0 && (other == index_.goal_line_walls[0] || other == index_.goal_line_walls[1])) {
      state_.contacts.ball_hit_goal_line = true;
    }
  }
  // A substep's contacts are simultaneous: a wall touched in the substep of
  // a robot's touch counts as after it.
  if (ball_wall) state_.contacts.ball_hit_wall = true;
  if (ball_robot || ball_wall) state_.contacts.ball_wall_after_touch = ball_wall;
  ball_touch_prev_.swap(ball_touch_now_);
  std::fill(ball_touch_now_.begin(), ball_touch_now_.end(), 0);
  const double* b = d->qpos + index_.ball_qpos;
  if (b[0] >= spec_.field.length / 2 - spec_.ball.radius && std::abs(b[1]) < spec_.goal.width / 2) {
    state_.contacts.ball_in_goal = true;
  }
}

// A front-face hit while driving forward sets the ball's speed along the
// heading to at least robot speed + kick speed + restitution x the approach
// speed (as the simulation's bumper does), rolling without slipping.
bool MujocoPhysics::kick(int robot, const mjContact& contact) {
  if (kick_speed_ <= 0) return false;
  mjData* d = data_.get();
  const RobotIndex& r = index_.robots[robot];
  const double yaw = d->qpos[r.qpos_yaw];
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double speed = d->qvel[r.dof_x] * c + d->qvel[r.dof_y] * s;
  const double local_x =
      (contact.pos[0] - d->qpos[r.qpos_x]) * c + (contact.pos[1] - d->qpos[r.qpos_y]) * s;
  if (speed <= kKickMinSpeed || local_x < spec_.robots[robot].length / 2 - 0.03) return false;
  double* v = d->qvel + index_.ball_dof;
  // The simulation's kick: the bumper's bounce (restitution times the
  // approach speed before this step) plus kick_speed.
  const double approach = speed - (ball_v_before_[0] * c + ball_v_before_[1] * s);
  const double along = v[0] * c + v[1] * s;
  const double target = speed + kick_speed_ + restitution_ * std::max(0.0, approach);
  if (along >= target) return true;
  v[0] += (target - along) * c;
  v[1] += (target - along) * s;
  roll_ball_without_slipping();
  touching_[robot] = 1;
  return true;
}

// MuJoCo's soft contacts return little of a ball's approach speed (about
// 0.1-0.25 of it, with friction); the field's walls and the robots' bodies
// bounce it as the simulation's do. On the first step of a contact with a
// wall, the net or a robot (other than a kick), the ball's velocity normal
// to the contact, relative to the other body's surface, becomes restitution
// times its approach speed before the step, its tangential part stays as it
// was before the step (the simulation's walls have no friction), and the
// ball rolls without slipping.
void MujocoPhysics::bounce(int other, const mjContact& contact) {
  mjData* d = data_.get();
  // The contact normal points from geom1 to geom2: turn it towards the ball.
  const double sign = contact.geom2 == index_.ball_geom ? 1.0 : -1.0;
  double nx = sign * contact.frame[0], ny = sign * contact.frame[1];
  const double len = std::hypot(nx, ny);
  if (len < 0.5) return;  // a contact from above or below, not a side
  nx /= len;
  ny /= len;
  // The other body's surface velocity at the contact (walls: 0).
  double ox = 0, oy = 0;
  const int robot = index_.geom_robot[static_cast<size_t>(other)];
  if (robot >= 0) {
    const RobotIndex& r = index_.robots[static_cast<size_t>(robot)];
    const double w = d->qvel[r.dof_yaw];
    ox = d->qvel[r.dof_x] - w * (contact.pos[1] - d->qpos[r.qpos_y]);
    oy = d->qvel[r.dof_y] + w * (contact.pos[0] - d->qpos[r.qpos_x]);
  }
  const double approach = (ball_v_before_[0] - ox) * nx + (ball_v_before_[1] - oy) * ny;
  if (approach >= 0) return;  // not moving into it
  double* v = d->qvel + index_.ball_dof;
  const double change = -(1.0 + restitution_) * approach;
  v[0] = ball_v_before_[0] + change * nx;
  v[1] = ball_v_before_[1] + change * ny;
  roll_ball_without_slipping();
}

// The spin of a ball rolling without slipping at its horizontal velocity
// (vx, vy): (-vy / r, vx / r) about the world's x and y axes; the spin
// about the vertical is kept. A free joint's rotational velocities are in
// the body's own frame (MuJoCo), so the world spin is rotated into it by
// the ball's orientation (world values written there directly are right
// only while the ball has not turned: a rolled ball would slip after every
// kick and bounce, and curve).
void MujocoPhysics::roll_ball_without_slipping() {
  mjData* d = data_.get();
  double* v = d->qvel + index_.ball_dof;
  const mjtNum* q = d->qpos + index_.ball_qpos + 3;
  mjtNum world[3];
  mju_rotVecQuat(world, v + 3, q);
  const double br = spec_.ball.radius;
  world[0] = -v[1] / br;
  world[1] = v[0] / br;
  mjtNum inverse[4];
  mju_negQuat(inverse, q);
  mju_rotVecQuat(v + 3, world, inverse);
}

void MujocoPhysics::read_state() {
  const mjData* d = data_.get();
  for (size_t i = 0; i < spec_.robots.size(); ++i) {
    const RobotIndex& r = index_.robots[i];
    RobotState& s = state_.robots[i];
    s.pose.x = d->qpos[r.qpos_x];
    s.pose.y = d->qpos[r.qpos_y];
    const double yaw = d->qpos[r.qpos_yaw];
    s.pose.theta = std::atan2(std::sin(yaw), std::cos(yaw));
    s.speed = d->qvel[r.dof_x] * std::cos(yaw) + d->qvel[r.dof_y] * std::sin(yaw);
    s.steer = 0.5 * (d->qpos[r.qpos_steer[0]] + d->qpos[r.qpos_steer[1]]);
  }
  state_.ball.x = d->qpos[index_.ball_qpos];
  state_.ball.y = d->qpos[index_.ball_qpos + 1];
  state_.ball.vx = d->qvel[index_.ball_dof];
  state_.ball.vy = d->qvel[index_.ball_dof + 1];
}

}  // namespace cvarl::world
