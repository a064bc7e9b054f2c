// The analytic pinhole model of a robot's camera (docs/world.md, "Camera").
//
// The optical centre sits `forward` metres ahead of the robot's centre along
// its heading, `mount_height` above the floor, pitched down by `tilt`.
// Camera axes follow OpenCV: x right, y down, z forward (optical axis).
// Square pixels: focal length f = (W/2) / tan(hfov/2) px; pixel (u, v) has
// its origin at the image's top-left corner, so the optical axis hits
// (W/2, H/2). Normalised coordinates: x = (u - W/2)/(W/2), y = (v - H/2)/(H/2).
#pragma once

#include <optional>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::vision {

// Points closer than this to the camera plane are behind it, m.
inline constexpr double kNearPlane = 0.01;

struct CameraPoint {
  double x = 0, y = 0, z = 0;  // camera coordinates: right, down, forward, m
};

struct CameraFrame {
  double origin[3] = {0, 0, 0};
  double right[3] = {0, 0, 0};
  double down[3] = {0, 0, 0};
  double fwd[3] = {0, 0, 0};
  double focal_px = 1;  // f, px
  double width = 1;     // image size, px
  double height = 1;

  CameraPoint to_camera(double x, double y, double z) const {
    const double dx = x - origin[0], dy = y - origin[1], dz = z - origin[2];
    return {dx * right[0] + dy * right[1] + dz * right[2],
            dx * down[0] + dy * down[1] + dz * down[2], dx * fwd[0] + dy * fwd[1] + dz * fwd[2]};
  }
  // Pixel coordinates of a camera point with p.z > 0.
  double u(const CameraPoint& p) const { return 0.5 * width + focal_px * p.x / p.z; }
  double v(const CameraPoint& p) const { return 0.5 * height + focal_px * p.y / p.z; }
  double norm_x(double u_px) const { return (u_px - 0.5 * width) / (0.5 * width); }
  double norm_y(double v_px) const { return (v_px - 0.5 * height) / (0.5 * height); }
};

CameraFrame camera_frame(const world::CameraSpec& camera, const world::Pose& robot);
// The same with cos/sin of the heading and of the tilt and the focal
// length precomputed (the per-step fast path).
CameraFrame camera_frame(const world::CameraSpec& camera, const world::Pose& robot, double c,
                         double s, double ct, double st, double focal_px);
// f = (W/2) / tan(hfov/2), px.
double focal_length_px(const world::CameraSpec& camera);

struct Pixel {
  double u = 0, v = 0;  // px, origin top-left, may lie outside the image
  double depth = 0;     // distance along the optical axis, m
};

// Projects the world point (x, y, z) into the camera of a robot at `robot`;
// nullopt when the point is behind the near plane. The result may lie
// outside the image; in_image() tells.
std::optional<Pixel> project_point(const world::WorldSpec& spec, const world::Pose& robot, double x,
                                   double y, double z);

inline bool in_image(const world::CameraSpec& camera, const Pixel& p) {
  return p.u >= 0 && p.u <= camera.width && p.v >= 0 && p.v <= camera.height;
}

}  // namespace cvarl::vision
