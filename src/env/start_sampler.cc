#include "cvarl/env/start_sampler.h"

#include <cmath>

#include "cvarl/core/error.h"
#include "cvarl/world/corner_fillets.h"
#include "cvarl/world/robot_body.h"

namespace cvarl::env {

namespace {

constexpr int kMaxTries = 10000;
constexpr double kClearance = 0.02;  // m between bodies at the start

bool robot_fits(const world::WorldSpec& spec, const world::WorldState& s, int i) {
  const world::BodyBox b = world::body_box(spec.robots[i], s.robots[i].pose);
  if (std::abs(b.cx) + world::extent_x(b) > 0.5 * spec.field.length) return false;
  if (std::abs(b.cy) + world::extent_y(b) > 0.5 * spec.field.width) return false;
  if (spec.field.corner_fillet > 0) {
    for (const world::CornerFillet& f : world::corner_fillets(spec.field)) {
      if (world::fillet_depth(f, b) > 0) return false;
    }
  }
  world::BodyBox grown = b;
  grown.half_length += kClearance;
  grown.half_width += kClearance;
  for (int j = 0; j < i; ++j) {
    if (world::box_penetration(grown, world::body_box(spec.robots[j], s.robots[j].pose)).hit)
      return false;
  }
  return true;
}

bool ball_fits(const world::WorldSpec& spec, const world::WorldState& s) {
  const double r = spec.ball.radius;
  if (std::abs(s.ball.x) + r > 0.5 * spec.field.length) return false;
  if (std::abs(s.ball.y) + r > 0.5 * spec.field.width) return false;
  if (spec.field.corner_fillet > 0) {
    for (const world::CornerFillet& f : world::corner_fillets(spec.field)) {
      if (world::fillet_depth(f, s.ball.x, s.ball.y, r) > 0) return false;
    }
  }
  for (size_t i = 0; i < spec.robots.size(); ++i) {
    const world::BodyBox b = world::body_box(spec.robots[i], s.robots[i].pose);
    const world::ClosestPoint q = world::closest_point(b, s.ball.x, s.ball.y);
    if (q.inside || std::hypot(s.ball.x - q.x, s.ball.y - q.y) < r + kClearance) return false;
  }
  return true;
}

}  // namespace

world::WorldState sample_start_state(const world::WorldSpec& spec, Rng& rng) {
  world::WorldState s;
  s.robots.resize(spec.robots.size());
  for (int attempt = 0; attempt < kMaxTries; ++attempt) {
    bool ok = true;
    for (size_t i = 0; i < spec.robots.size() && ok; ++i) {
      const world::Region& r = spec.robots[i].start;
      world::RobotState& rs = s.robots[i];
      rs = world::RobotState{};
      rs.pose.x = uniform(rng, r.x_min, r.x_max);
      rs.pose.y = uniform(rng, r.y_min, r.y_max);
      rs.pose.theta = uniform(rng, r.theta_min, r.theta_max);
      ok = robot_fits(spec, s, static_cast<int>(i));
    }
    if (!ok) continue;
    const world::Region& b = spec.ball_start;
    s.ball = world::BallState{};
    s.ball.x = uniform(rng, b.x_min, b.x_max);
    s.ball.y = uniform(rng, b.y_min, b.y_max);
    if (ball_fits(spec, s)) return s;
  }
  throw InputError(
      "world start regions: no start clear of the walls, the corner fillets and "
      "the other bodies in " +
      std::to_string(kMaxTries) + " draws; widen robots[].start or ball_start");
}

}  // namespace cvarl::env
