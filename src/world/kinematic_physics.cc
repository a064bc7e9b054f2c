#include "cvarl/world/kinematic_physics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cvarl/world/corner_fillets.h"
#include "cvarl/world/goal_geometry.h"
#include "cvarl/world/robot_body.h"

namespace cvarl::world {

namespace {

double approach(double value, double target, double max_change) {
  if (target > value) return std::min(target, value + max_change);
  return std::max(target, value - max_change);
}

// sin(a) / a, accurate for the small half-angles of one substep.
double sinc(double a) {
  const double a2 = a * a;
  if (a2 < 1e-4) return 1.0 - a2 / 6.0 + a2 * a2 / 120.0;
  return std::sin(a) / a;
}

// sin and cos of an angle that is usually tiny (half a substep's turn).
void small_sincos(double a, double& s, double& c) {
  const double a2 = a * a;
  if (a2 < 2.5e-3) {  // |a| < 0.05: Taylor terms to a^7 / a^6, error < 1e-15
    s = a * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0)));
    c = 1.0 - a2 / 2.0 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0));
    return;
  }
  s = std::sin(a);
  c = std::cos(a);
}

// Slack on the contact tests' bounding circles (m): a pair skipped is at
// least this far from touching, many orders above the rounding of the exact
// tests, so skipping it changes no result.
constexpr double kReachMargin = 1e-6;

// Whether the offset (dx, dy) is longer than `reach`.
bool beyond(double dx, double dy, double reach) { return dx * dx + dy * dy > reach * reach; }

}  // namespace

KinematicPhysics::KinematicPhysics(WorldSpec spec) : spec_(std::move(spec)) {
  const size_t n = spec_.robots.size();
  state_.robots.resize(n);
  tan_steer_.assign(n, 0.0);
  cached_steer_.assign(n, 0.0);
  yaw_rate_.assign(n, 0.0);
  for (const RobotSpec& r : spec_.robots) {
    reach_.push_back(0.5 * std::hypot(r.length, r.width) + kReachMargin);
  }
  cos_.assign(n, 1.0);
  sin_.assign(n, 0.0);
  filleted_ = spec_.field.corner_fillet > 0;
  fillets_ = corner_fillets(spec_.field);
}

void KinematicPhysics::reset(const WorldState& initial, std::uint64_t /*seed*/) {
  state_ = initial;
  state_.robots.resize(spec_.robots.size());
  state_.contacts = Contacts{};
  state_.step = 0;
  for (size_t i = 0; i < state_.robots.size(); ++i) {
    cached_steer_[i] = state_.robots[i].steer;
    tan_steer_[i] = std::tan(cached_steer_[i]);
    cos_[i] = std::cos(state_.robots[i].pose.theta);
    sin_[i] = std::sin(state_.robots[i].pose.theta);
  }
}

void KinematicPhysics::step(std::span<const Action> actions) {
  state_.contacts = Contacts{};
  const int n = std::max(1, spec_.substeps);
  const double dt = spec_.control_period / n;
  for (int k = 0; k < n; ++k) substep(actions, dt);
  ++state_.step;
}

void KinematicPhysics::substep(std::span<const Action> actions, double dt) {
  const int n = static_cast<int>(state_.robots.size());
  for (int i = 0; i < n; ++i)
    drive_robot(i, i < static_cast<int>(actions.size()) ? actions[i] : Action{}, dt);
  // Walls first (driving or turning may have pushed a body into one), then
  // robot pairs (which respect the walls); repeat while any pair touched,
  // since separating one pair may push a robot into a third.
  for (int round = 0; round < 4; ++round) {
    for (int i = 0; i < n; ++i) keep_robot_in_field(i);
    if (!separate_robots()) break;
  }
  roll_ball(dt);
  for (int i = 0; i < n; ++i) ball_robot_contact(i);
  ball_walls();
}

// 4-wheel opposite-phase steering: front wheels at +delta, rear at -delta,
// so the turning centre lies on the lateral line through the body centre,
// the centre moves along the heading and yaw rate = v tan(delta) / (L/2).
// Within a substep v and delta are held, so the centre moves on an exact
// circular arc (chord length v dt sinc(w dt / 2) at mid-arc heading).
void KinematicPhysics::drive_robot(int i, const Action& a, double dt) {
  const RobotSpec& rs = spec_.robots[i];
  RobotState& r = state_.robots[i];
  const double target_speed = std::clamp(a.v, -1, 1) * rs.top_speed;
  const double target_steer = std::clamp(a.phi, -1, 1) * rs.steer_limit;
  r.speed = approach(r.speed, target_speed, rs.accel * dt);
  r.steer = approach(r.steer, target_steer, rs.steer_rate * dt);
  if (r.steer != cached_steer_[i]) {
    cached_steer_[i] = r.steer;
    tan_steer_[i] = std::tan(r.steer);
  }
  const double w = r.speed * tan_steer_[i] / (0.5 * rs.wheelbase);
  yaw_rate_[i] = w;
  if (r.speed == 0.0) return;
  const double half = 0.5 * w * dt;
  // Rotations by `half` from the cached heading: mid-arc and new heading.
  double ch, sh;
  small_sincos(half, sh, ch);
  const double c0 = cos_[i], s0 = sin_[i];
  const double cm = c0 * ch - s0 * sh;
  const double sm = s0 * ch + c0 * sh;
  const double chord = r.speed * dt * sinc(half);
  r.pose.x += chord * cm;
  r.pose.y += chord * sm;
  if (half != 0.0) {
    r.pose.theta = wrap_angle(r.pose.theta + w * dt);
    // The new heading is the mid-arc one turned by `half` again; rotating
    // the cached pair saves a cos and a sin per substep. reset() recomputes
    // it from theta, and within a trial the pair stays on the unit circle
    // to ~1e-14 (KinematicPhysics.CachedHeadingStaysOnTheta).
    cos_[i] = cm * ch - sm * sh;
    sin_[i] = sm * ch + cm * sh;
  }
}

BodyBox KinematicPhysics::box(int i) const {
  const RobotSpec& rs = spec_.robots[i];
  const Pose& p = state_.robots[i].pose;
  return {p.x, p.y, cos_[i], sin_[i], 0.5 * rs.length, 0.5 * rs.width};
}

// Pairwise box overlap: each robot of a touching pair moves back half the
// penetration depth along the separating normal. Touching (overlap > 0 at
// any substep) is reported as contacts.robot_robot.
bool KinematicPhysics::separate_robots() {
  const int n = static_cast<int>(state_.robots.size());
  bool touched = false;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      RobotState& a = state_.robots[i];
      RobotState& b = state_.robots[j];
      if (beyond(a.pose.x - b.pose.x, a.pose.y - b.pose.y, reach_[i] + reach_[j])) continue;
      const Penetration p = box_penetration(box(i), box(j));
      if (!p.hit) continue;
      state_.contacts.robot_robot = true;
      touched = true;
      // Half the depth each; what a wall stops one robot from taking, the
      // other takes.
      const double h = 0.5 * p.depth;
      const double ax = a.pose.x, ay = a.pose.y;
      a.pose.x -= p.nx * h;
      a.pose.y -= p.ny * h;
      keep_robot_in_field(i);
      const double moved = -((a.pose.x - ax) * p.nx + (a.pose.y - ay) * p.ny);
      const double rest = p.depth - moved;
      b.pose.x += p.nx * rest;
      b.pose.y += p.ny * rest;
      keep_robot_in_field(j);
    }
  }
  return touched;
}

// Robots never leave the field: the body's bounding box is clamped inside
// the walls (the goal mouth is closed to robots; the goal is a flat patch
// in the wall for them).
void KinematicPhysics::keep_robot_in_field(int i) {
  RobotState& r = state_.robots[i];
  const BodyBox b = box(i);
  const double ex = extent_x(b);
  const double ey = extent_y(b);
  const double hx = 0.5 * spec_.field.length;
  const double hy = 0.5 * spec_.field.width;
  const double x = std::clamp(r.pose.x, -hx + ex, hx - ex);
  const double y = std::clamp(r.pose.y, -hy + ey, hy - ey);
  if (x != r.pose.x || y != r.pose.y) state_.contacts.robots_at_wall |= robot_bit(i);
  r.pose.x = x;
  r.pose.y = y;
  if (!filleted_) return;
  // A corner's fillet pushes the body out along its normal, away from both
  // walls of that corner.
  for (const CornerFillet& f : fillets_) {
    const double d = fillet_depth(f, box(i));
    if (d <= 0) continue;
    r.pose.x -= f.ux * d;
    r.pose.y -= f.uy * d;
    state_.contacts.robots_at_wall |= robot_bit(i);
  }
}

// Constant rolling deceleration; the last partial substep stops the ball
// exactly at v^2 / (2 decel) from where its speed was v.
void KinematicPhysics::roll_ball(double dt) {
  BallState& b = state_.ball;
  const double speed = std::hypot(b.vx, b.vy);
  if (speed <= 0) return;
  const double decel = spec_.ball.deceleration;
  const double ux = b.vx / speed;
  const double uy = b.vy / speed;
  if (speed <= decel * dt) {
    const double d = decel > 0 ? speed * speed / (2 * decel) : speed * dt;
    b.x += ux * d;
    b.y += uy * d;
    b.vx = b.vy = 0;
    return;
  }
  const double next = speed - decel * dt;
  const double d = 0.5 * (speed + next) * dt;
  b.x += ux * d;
  b.y += uy * d;
  b.vx = ux * next;
  b.vy = uy * next;
}

// Ball against a robot body (circle vs box). The ball is moved out of the
// body along the contact normal n. If it approaches the body's surface
// point (relative normal speed < 0) it leaves with the surface point's
// normal speed plus restitution times its approach speed; a robot moving
// forward whose front bumper makes the contact adds ball.kick_speed.
// Tangential ball velocity is kept (no friction with robots).
void KinematicPhysics::ball_robot_contact(int i) {
  RobotState& r = state_.robots[i];
  BallState& ball = state_.ball;
  const double rad = spec_.ball.radius;
  if (beyond(ball.x - r.pose.x, ball.y - r.pose.y, reach_[i] + rad)) return;
  const BodyBox box = this->box(i);
  const ClosestPoint q = closest_point(box, ball.x, ball.y);
  double nx, ny;
  bool front;
  if (q.inside) {
    // Centre inside the body: leave through the nearest face.
    const double lx = (ball.x - box.cx) * box.c + (ball.y - box.cy) * box.s;
    const double ly = -(ball.x - box.cx) * box.s + (ball.y - box.cy) * box.c;
    const double pen_x = box.half_length - std::abs(lx);
    const double pen_y = box.half_width - std::abs(ly);
    double lnx = 0, lny = 0, sx, sy;
    if (pen_x < pen_y) {
      lnx = lx >= 0 ? 1 : -1;
      sx = lnx * box.half_length;
      sy = ly;
    } else {
      lny = ly >= 0 ? 1 : -1;
      sx = lx;
      sy = lny * box.half_width;
    }
    nx = lnx * box.c - lny * box.s;
    ny = lnx * box.s + lny * box.c;
    ball.x = box.cx + sx * box.c - sy * box.s + nx * rad;
    ball.y = box.cy + sx * box.s + sy * box.c + ny * rad;
    front = lnx > 0;
  } else {
    const double dx = ball.x - q.x;
    const double dy = ball.y - q.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 >= rad * rad) return;
    const double d = std::sqrt(d2);
    nx = dx / d;
    ny = dy / d;
    ball.x = q.x + nx * rad;
    ball.y = q.y + ny * rad;
    front = q.local_x >= box.half_length - 1e-9;
  }
  state_.contacts.ball_touched_by = i;
  state_.contacts.ball_wall_after_touch = false;  // ball_walls follows in this substep
  // Velocity of the body's surface point at the contact.
  const double rx = ball.x - nx * rad - r.pose.x;
  const double ry = ball.y - ny * rad - r.pose.y;
  const double w = yaw_rate_[i];
  const double px = r.speed * box.c - w * ry;
  const double py = r.speed * box.s + w * rx;
  const double surface_n = px * nx + py * ny;
  const double ball_n = ball.vx * nx + ball.vy * ny;
  const double rel = ball_n - surface_n;
  if (rel >= 0) return;  // already separating
  double out_n = surface_n - spec_.ball.restitution * rel;
  if (front && r.speed > 0) out_n += spec_.ball.kick_speed;
  ball.vx += (out_n - ball_n) * nx;
  ball.vy += (out_n - ball_n) * ny;
}

// Walls bounce the ball with restitution, and so do the corner fillets
// ([world.field] corner_fillet). The goal-line wall is open over the mouth
// (|y| < goal.width / 2): there the ball enters the net box, which also
// bounces it. Touching the goal-line wall outside the mouth is reported as
// contacts.ball_hit_goal_line; a goal-line corner's fillet is not the goal
// line. Any of these touches is reported as contacts.ball_hit_wall and
// ball_wall_after_touch (this runs after the substep's ball-robot contacts).
void KinematicPhysics::ball_walls() {
  BallState& b = state_.ball;
  const double rad = spec_.ball.radius;
  const double e = spec_.ball.restitution;
  const double hx = 0.5 * spec_.field.length;
  const double hy = 0.5 * spec_.field.width;
  const double mouth = 0.5 * spec_.goal.width;
  bool hit = false;  // the ball touched a wall, a fillet or the net box
  auto bounce_max = [e, &hit](double& p, double& v, double limit) {
    if (p > limit) {
      p = limit;
      if (v > 0) v = -e * v;
      hit = true;
    }
  };
  auto bounce_min = [e, &hit](double& p, double& v, double limit) {
    if (p < limit) {
      p = limit;
      if (v < 0) v = -e * v;
      hit = true;
    }
  };
  // The corner fillets first: pushing the ball out of one moves it away
  // from both walls of that corner. Not in the net box (x > length/2).
  if (filleted_ && b.x <= hx) {
    for (const CornerFillet& f : fillets_) {
      const double d = fillet_depth(f, b.x, b.y, rad);
      if (d <= 0) continue;
      hit = true;
      b.x -= f.ux * d;
      b.y -= f.uy * d;
      const double vn = b.vx * f.ux + b.vy * f.uy;
      if (vn > 0) {
        b.vx -= (1 + e) * vn * f.ux;
        b.vy -= (1 + e) * vn * f.uy;
      }
    }
  }
  bounce_min(b.x, b.vx, -hx + rad);
  const bool in_net = b.x > hx - rad && std::abs(b.y) < mouth;
  if (in_net) {
    state_.contacts.ball_in_goal = true;
    bounce_max(b.x, b.vx, hx + spec_.goal.depth - rad);
    if (b.x > hx) {
      bounce_max(b.y, b.vy, mouth - rad);
      bounce_min(b.y, b.vy, -mouth + rad);
    }
  } else {
    if (b.x > hx - rad) state_.contacts.ball_hit_goal_line = true;
    bounce_max(b.x, b.vx, hx - rad);
  }
  bounce_max(b.y, b.vy, hy - rad);
  bounce_min(b.y, b.vy, -hy + rad);
  if (hit) {
    state_.contacts.ball_hit_wall = true;
    state_.contacts.ball_wall_after_touch = true;
  }
}

}  // namespace cvarl::world
