#include "cvarl/vision/pinhole_camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cvarl/vision/projection_clip.h"
#include "cvarl/world/goal_geometry.h"

namespace cvarl::vision {

using world::Features;
using world::TargetKind;

namespace {

void set_invisible(Features& f) {
  f.visible = false;
  f.v.fill(0.0);
}

// Clipped pixel box [u0, u1] x [v0, v1]; empty when u1 <= u0 or v1 <= v0.
struct Box {
  double u0, v0, u1, v1;
  double w() const { return u1 - u0; }
  double h() const { return v1 - v0; }
};

Box clip_box(Box b, double width, double height) {
  return {std::max(b.u0, 0.0), std::max(b.v0, 0.0), std::min(b.u1, width), std::min(b.v1, height)};
}

}  // namespace

PinholeCamera::PinholeCamera(world::WorldSpec spec, std::uint64_t seed)
    : spec_(std::move(spec)),
      rng_(seed),
      cos_tilt_(std::cos(spec_.camera.tilt)),
      sin_tilt_(std::sin(spec_.camera.tilt)),
      focal_px_(focal_length_px(spec_.camera)) {
  boxes_.resize(spec_.robots.size());
  const size_t n = spec_.robots.size();
  skipped_.assign(
      n, std::vector<char>(static_cast<size_t>(world::num_targets(static_cast<int>(n))), 0));
}

void PinholeCamera::reset(std::uint64_t seed) { rng_.seed(seed); }

void PinholeCamera::skip(int robot, int target_index) {
  if (robot < 0 || static_cast<size_t>(robot) >= skipped_.size() || target_index < 0 ||
      static_cast<size_t>(target_index) >= skipped_[static_cast<size_t>(robot)].size()) {
    throw std::out_of_range("PinholeCamera::skip: no such robot or target");
  }
  skipped_[static_cast<size_t>(robot)][static_cast<size_t>(target_index)] = 1;
}

void PinholeCamera::observe(const world::WorldState& state, int robot, world::Observation& out) {
  update_boxes(state);
  observe_with_boxes(state, robot, out);
}

// Every robot's body box once per step, not once per observer.
void PinholeCamera::observe_all(const world::WorldState& state, std::span<world::Observation> out) {
  update_boxes(state);
  for (size_t i = 0; i < out.size(); ++i) observe_with_boxes(state, static_cast<int>(i), out[i]);
}

void PinholeCamera::update_boxes(const world::WorldState& state) {
  for (size_t i = 0; i < boxes_.size(); ++i)
    boxes_[i] = world::body_box(spec_.robots[i], state.robots[i].pose);
}

void PinholeCamera::observe_with_boxes(const world::WorldState& state, int robot,
                                       world::Observation& out) {
  const int n = static_cast<int>(spec_.robots.size());
  world::lay_out_observation(robot, n, out);
  const world::BodyBox& me = boxes_[robot];
  frame_ = camera_frame(spec_.camera, state.robots[robot].pose, me.c, me.s, cos_tilt_, sin_tilt_,
                        focal_px_);

  const std::vector<char>& skip = skipped_[static_cast<size_t>(robot)];
  if (skip[0])
    set_invisible(out.targets[0]);
  else
    observe_ball(state, robot, out.targets[0]);
  if (skip[1])
    set_invisible(out.targets[1]);
  else
    observe_goal(robot, out.targets[1]);
  for (size_t k = 2; k < out.targets.size(); ++k) {
    Features& f = out.targets[k];
    if (skip[k])
      set_invisible(f);
    else
      observe_robot(robot, f.robot, f);
  }
  if (spec_.camera.noise_std > 0) {
    for (Features& f : out.targets) add_noise(f);
  }
}

bool PinholeCamera::occluded(int observer, int except, double x, double y, double z) const {
  const double p1[3] = {x, y, z};
  for (size_t i = 0; i < boxes_.size(); ++i) {
    const int r = static_cast<int>(i);
    if (r == observer || r == except) continue;
    if (world::segment_hits_body(boxes_[i], spec_.robots[i].height, frame_.origin, p1)) return true;
  }
  return false;
}

// The sphere's image is approximated by the circle of radius
// f * r / sqrt(d^2 - r^2) around the projected centre (d: distance from the
// optical centre), exact on the optical axis.
void PinholeCamera::observe_ball(const world::WorldState& state, int robot, Features& f) const {
  const double r = spec_.ball.radius;
  const CameraPoint p = frame_.to_camera(state.ball.x, state.ball.y, r);
  if (p.z < kNearPlane + r) return set_invisible(f);
  const double d2 = p.x * p.x + p.y * p.y + p.z * p.z;
  const double rad = frame_.focal_px * r / std::sqrt(std::max(d2 - r * r, 1e-12));
  const double u = frame_.u(p);
  const double v = frame_.v(p);
  const Box b = clip_box({u - rad, v - rad, u + rad, v + rad}, frame_.width, frame_.height);
  if (b.w() <= 0 || b.h() <= 0 || b.w() * b.h() < spec_.camera.min_pixels) return set_invisible(f);
  if (occluded(robot, -1, state.ball.x, state.ball.y, r)) return set_invisible(f);
  f.visible = true;
  f.v.fill(0.0);
  f.v[0] = frame_.norm_x(0.5 * (b.u0 + b.u1));
  f.v[1] = frame_.norm_y(0.5 * (b.v0 + b.v1));
  f.v[2] = b.w() / frame_.width;
  f.v[3] = b.h() / frame_.height;
}

// Corners behind the near plane are projected as if at the near plane
// (z clamped to kNearPlane), which throws them far outside the image in
// the right direction before the clamp to [-1, 1].
void PinholeCamera::observe_goal(int robot, Features& f) const {
  const auto corners = world::goal_corners(spec_);
  CameraPoint cam[4];
  for (int i = 0; i < 4; ++i)
    cam[i] = frame_.to_camera(corners[i][0], corners[i][1], corners[i][2]);
  const Polygon2 visible =
      clip_to_image(project_clipped(frame_, cam, 4), frame_.width, frame_.height);
  const AreaCentroid ac = area_centroid(visible);
  if (ac.area <= 0 || ac.area < spec_.camera.min_pixels) return set_invisible(f);
  // Occlusion: the ray through the visible centroid, up to the goal plane.
  const double rx = (ac.u - 0.5 * frame_.width) / frame_.focal_px;
  const double ry = (ac.v - 0.5 * frame_.height) / frame_.focal_px;
  double dir[3];
  for (int k = 0; k < 3; ++k) dir[k] = rx * frame_.right[k] + ry * frame_.down[k] + frame_.fwd[k];
  const double gx = world::goal_line_x(spec_);
  if (dir[0] > 1e-9) {
    const double t = (gx - frame_.origin[0]) / dir[0];
    if (occluded(robot, -1, gx, frame_.origin[1] + t * dir[1], frame_.origin[2] + t * dir[2]))
      return set_invisible(f);
  }
  f.visible = true;
  for (int i = 0; i < 4; ++i) {
    CameraPoint p = cam[i];
    p.z = std::max(p.z, kNearPlane);
    f.v[2 * i] = std::clamp(frame_.norm_x(frame_.u(p)), -1.0, 1.0);
    f.v[2 * i + 1] = std::clamp(frame_.norm_y(frame_.v(p)), -1.0, 1.0);
  }
  f.v[8] = frame_.norm_x(ac.u);
  f.v[9] = frame_.norm_y(ac.v);
  f.v[10] = ac.area / (frame_.width * frame_.height);
}

// The body box (footprint x [0, height]) clipped to the near plane: its
// image bounding box is the bounding box of the projected vertices in
// front of the plane and of the edges' crossings with it.
void PinholeCamera::observe_robot(int robot, int target, Features& f) const {
  const world::BodyBox& b = boxes_[target];
  const double h = spec_.robots[target].height;
  const double lx[4] = {b.half_length, b.half_length, -b.half_length, -b.half_length};
  const double ly[4] = {b.half_width, -b.half_width, -b.half_width, b.half_width};
  CameraPoint cam[8];
  for (int i = 0; i < 4; ++i) {
    const double x = b.cx + lx[i] * b.c - ly[i] * b.s;
    const double y = b.cy + lx[i] * b.s + ly[i] * b.c;
    cam[i] = frame_.to_camera(x, y, 0.0);
    cam[i + 4] = frame_.to_camera(x, y, h);
  }
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  auto include = [&](const CameraPoint& p) {
    const double u = frame_.u(p);
    const double v = frame_.v(p);
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  };
  bool any = false;
  for (const CameraPoint& p : cam) {
    if (p.z >= kNearPlane) {
      include(p);
      any = true;
    }
  }
  if (!any) return set_invisible(f);
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kEdges) {
    const CameraPoint& a = cam[e[0]];
    const CameraPoint& c = cam[e[1]];
    if ((a.z >= kNearPlane) == (c.z >= kNearPlane)) continue;
    const double t = (kNearPlane - a.z) / (c.z - a.z);
    include({a.x + t * (c.x - a.x), a.y + t * (c.y - a.y), kNearPlane});
  }
  const Box box = clip_box({u0, v0, u1, v1}, frame_.width, frame_.height);
  if (box.w() <= 0 || box.h() <= 0 || box.w() * box.h() < spec_.camera.min_pixels)
    return set_invisible(f);
  if (occluded(robot, target, b.cx, b.cy, 0.5 * h)) return set_invisible(f);
  // Heading cue from the two top markers at +-length/4 along the body axis.
  const double q = 0.5 * b.half_length;
  CameraPoint front = frame_.to_camera(b.cx + q * b.c, b.cy + q * b.s, h);
  CameraPoint back = frame_.to_camera(b.cx - q * b.c, b.cy - q * b.s, h);
  front.z = std::max(front.z, kNearPlane);
  back.z = std::max(back.z, kNearPlane);
  f.visible = true;
  f.v.fill(0.0);
  f.v[0] = frame_.norm_x(0.5 * (box.u0 + box.u1));
  f.v[1] = frame_.norm_y(0.5 * (box.v0 + box.v1));
  f.v[2] = box.w() / frame_.width;
  f.v[3] = box.h() / frame_.height;
  f.v[4] = std::clamp((frame_.u(front) - frame_.u(back)) / box.w(), -1.0, 1.0);
}

// Gaussian draws in pairs, one pair per two entries (an odd count's last
// entry takes the first of a pair and the second is dropped, so each
// target's noise is drawn on its own); invisible targets draw nothing.
void PinholeCamera::add_noise(Features& f) {
  if (!f.visible) return;
  const double sd = spec_.camera.noise_std;
  const int n = f.size();
  for (int i = 0; i < n; i += 2) {
    const NormalPair z = normal_pair(rng_);
    f.v[i] += sd * z.a;
    if (i + 1 < n) f.v[i + 1] += sd * z.b;
  }
}

}  // namespace cvarl::vision
