#include "cvarl/vision/pinhole_projection.h"

#include <cmath>

namespace cvarl::vision {

CameraFrame camera_frame(const world::CameraSpec& camera, const world::Pose& robot) {
  return camera_frame(camera, robot, std::cos(robot.theta), std::sin(robot.theta),
                      std::cos(camera.tilt), std::sin(camera.tilt), focal_length_px(camera));
}

double focal_length_px(const world::CameraSpec& camera) {
  return 0.5 * camera.width / std::tan(0.5 * camera.hfov);
}

CameraFrame camera_frame(const world::CameraSpec& camera, const world::Pose& robot, double c,
                         double s, double ct, double st, double focal_px) {
  CameraFrame f;
  f.origin[0] = robot.x + camera.forward * c;
  f.origin[1] = robot.y + camera.forward * s;
  f.origin[2] = camera.mount_height;
  // forward: heading pitched down by tilt; right: heading turned -90 deg;
  // down = forward x right (right-handed x right, y down, z forward).
  f.fwd[0] = c * ct;
  f.fwd[1] = s * ct;
  f.fwd[2] = -st;
  f.right[0] = s;
  f.right[1] = -c;
  f.right[2] = 0;
  f.down[0] = -st * c;
  f.down[1] = -st * s;
  f.down[2] = -ct;
  f.width = camera.width;
  f.height = camera.height;
  f.focal_px = focal_px;
  return f;
}

std::optional<Pixel> project_point(const world::WorldSpec& spec, const world::Pose& robot, double x,
                                   double y, double z) {
  const CameraFrame f = camera_frame(spec.camera, robot);
  const CameraPoint p = f.to_camera(x, y, z);
  if (p.z < kNearPlane) return std::nullopt;
  return Pixel{f.u(p), f.v(p), p.z};
}

}  // namespace cvarl::vision
