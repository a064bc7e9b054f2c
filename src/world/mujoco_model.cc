#include "cvarl/world/mujoco_model.h"

#include <cmath>
#include <cstring>
#include <string_view>

#include "cvarl/core/error.h"
#include "cvarl/world/mujoco_errors.h"
#include "cvarl/world/mujoco_mjcf.h"

namespace cvarl::world {
namespace {

int id_of(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw RunError("MuJoCo field model: missing object \"" + name + "\"");
  return id;
}

int joint_qpos(const mjModel* m, const std::string& name) {
  return m->jnt_qposadr[id_of(m, mjOBJ_JOINT, name)];
}
int joint_dof(const mjModel* m, const std::string& name) {
  return m->jnt_dofadr[id_of(m, mjOBJ_JOINT, name)];
}

}  // namespace

MjModelPtr compile_mjcf(const std::string& xml) {
  install_mujoco_handlers();
  // mjVFS holds fixed arrays (large): keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "cvarl_field.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    throw RunError("MuJoCo: cannot create the in-memory model file");
  }
  const int f = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[f], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), err, sizeof(err));
  mj_deleteVFS(vfs.get());
  if (!m) throw RunError(std::string("MuJoCo cannot compile the field model: ") + err);
  return MjModelPtr(m);
}

FieldIndex index_field_model(const mjModel* m, int num_robots) {
  FieldIndex idx;
  idx.ball_body = id_of(m, mjOBJ_BODY, "ball");
  idx.ball_geom = id_of(m, mjOBJ_GEOM, "ball");
  idx.ball_qpos = joint_qpos(m, "ball");
  idx.ball_dof = joint_dof(m, "ball");
  idx.floor_geom = id_of(m, mjOBJ_GEOM, "floor");
  idx.goal_line_walls = {mj_name2id(m, mjOBJ_GEOM, "wall_goal_left"),
                         mj_name2id(m, mjOBJ_GEOM, "wall_goal_right")};
  idx.geom_robot.assign(m->ngeom, -1);
  for (int i = 0; i < num_robots; ++i) {
    const std::string p = robot_prefix(i);
    RobotIndex r;
    r.body = id_of(m, mjOBJ_BODY, p);
    r.qpos_x = joint_qpos(m, p + "_x");
    r.qpos_y = joint_qpos(m, p + "_y");
    r.qpos_z = joint_qpos(m, p + "_z");
    r.qpos_yaw = joint_qpos(m, p + "_yaw");
    r.dof_x = joint_dof(m, p + "_x");
    r.dof_y = joint_dof(m, p + "_y");
    r.dof_yaw = joint_dof(m, p + "_yaw");
    for (int k = 0; k < 4; ++k) {
      const std::string w = kWheelNames[k];
      r.qpos_steer[k] = joint_qpos(m, p + "_steer_" + w);
      r.dof_roll[k] = joint_dof(m, p + "_roll_" + w);
      r.act_steer[k] = id_of(m, mjOBJ_ACTUATOR, p + "_steer_" + w);
      r.act_drive[k] = id_of(m, mjOBJ_ACTUATOR, p + "_drive_" + w);
    }
    r.camera = id_of(m, mjOBJ_CAMERA, p + "_cam");
    if (m->nuser_cam > 0) r.lens_offset = m->cam_user[r.camera * m->nuser_cam];
    r.geoms = {id_of(m, mjOBJ_GEOM, p + "_body"), id_of(m, mjOBJ_GEOM, p + "_marker_front"),
               id_of(m, mjOBJ_GEOM, p + "_marker_back")};
    idx.robots.push_back(r);
  }
  // A geom belongs to robot i if its body's root is robot i's chassis; the
  // walls and the net are known by their names.
  idx.geom_wall.assign(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    const std::string_view n = name ? name : "";
    idx.geom_wall[g] = n.starts_with("wall_") || n.starts_with("goal_side_") || n == "goal_back";
    const int root = m->body_rootid[m->geom_bodyid[g]];
    for (int i = 0; i < num_robots; ++i) {
      if (root == idx.robots[i].body) idx.geom_robot[g] = i;
    }
  }
  return idx;
}

void place_state(const mjModel* m, mjData* d, const FieldIndex& idx, const WorldState& state,
                 double ball_radius) {
  const size_t n = std::min(state.robots.size(), idx.robots.size());
  for (size_t i = 0; i < n; ++i) {
    const RobotIndex& r = idx.robots[i];
    const RobotState& s = state.robots[i];
    d->qpos[r.qpos_x] = s.pose.x;
    d->qpos[r.qpos_y] = s.pose.y;
    d->qpos[r.qpos_z] = 0.0;
    d->qpos[r.qpos_yaw] = s.pose.theta;
    for (int k = 0; k < 4; ++k) d->qpos[r.qpos_steer[k]] = k < 2 ? s.steer : -s.steer;
  }
  double* b = d->qpos + idx.ball_qpos;
  b[0] = state.ball.x;
  b[1] = state.ball.y;
  b[2] = ball_radius;
  b[3] = 1;
  b[4] = b[5] = b[6] = 0;
  mj_kinematics(m, d);
  mj_camlight(m, d);
}

}  // namespace cvarl::world
