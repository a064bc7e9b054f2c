// A compiled field model (world/mujoco_mjcf.h) and the addresses of its
// pieces, shared by the MuJoCo physics and the renderer, which places a
// WorldState into its own copy of the model.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::world {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Compiles an MJCF document held in memory; throws cvarl::RunError with
// MuJoCo's message if it does not compile.
MjModelPtr compile_mjcf(const std::string& xml);

struct RobotIndex {
  int body = -1;  // chassis body id
  int qpos_x = -1, qpos_y = -1, qpos_z = -1, qpos_yaw = -1;
  int dof_x = -1, dof_y = -1, dof_yaw = -1;
  std::array<int, 4> qpos_steer{}, dof_roll{};
  std::array<int, 4> act_steer{}, act_drive{};
  int camera = -1;
  // The camera's principal point right of the image centre, a fraction of
  // the image width (its MJCF user value; the renderer shifts the frustum).
  double lens_offset = 0.0;
  std::array<int, 3> geoms{};  // body, marker_front, marker_back
};

struct FieldIndex {
  std::vector<RobotIndex> robots;
  int ball_body = -1, ball_geom = -1, ball_qpos = -1, ball_dof = -1;
  int floor_geom = -1;
  std::array<int, 2> goal_line_walls{};  // the goal wall on either side of the mouth (or -1)
  // For every geom: the robot it belongs to, or -1.
  std::vector<int> geom_robot;
  // For every geom: 1 for the field's walls and the goal's net ("wall_*",
  // "goal_side_*", "goal_back"), which a robot can be pressed against.
  std::vector<char> geom_wall;
};

// Looks every named piece up; throws RunError if one is missing.
FieldIndex index_field_model(const mjModel* m, int num_robots);

// Writes poses, steering angles and the ball of `state` into `d` (robots
// resting on the floor, the ball on the floor) and runs forward kinematics
// and the camera placement (no dynamics): enough to render.
void place_state(const mjModel* m, mjData* d, const FieldIndex& idx, const WorldState& state,
                 double ball_radius);

}  // namespace cvarl::world
