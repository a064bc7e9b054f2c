// assets/field_example.xml is the generator's output for the two-robot test
// world with two differently mounted cameras (example_real()), kept so the
// model can be read (and opened in MuJoCo's viewer) without running cvarl.
// Regenerate with CVARL_UPDATE_ASSETS=1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "cvarl/core/atomic_file.h"
#include "cvarl/world/mujoco_mjcf.h"
#include "cvarl/world/mujoco_model.h"
#include "vision/real_fixture.h"

namespace cvarl::world {
namespace {

// Two robots whose cameras differ as configs/paper.toml's do.
RealSpec example_real() {
  RealSpec real;
  real.camera_tilt = {0.35, 0.45};
  real.camera_height = {0.35, 0.38};
  real.camera_hfov = {1.2, 1.1};
  real.camera_roll = {0.0, 0.04};
  real.camera_lens_offset = {0.0, 0.03};
  return real;
}

// The camera's optical axis (its -z) and image right axis (its x) in the
// chassis frame, from the compiled orientation.
void camera_axes(const mjModel* m, int cam, double fwd[3], double right[3]) {
  mjtNum mat[9];
  mju_quat2Mat(mat, m->cam_quat + 4 * cam);
  for (int k = 0; k < 3; ++k) {
    right[k] = mat[3 * k + 0];
    fwd[k] = -mat[3 * k + 2];
  }
}

TEST(MujocoAsset, ExampleModelIsTheGeneratorsOutput) {
  const std::filesystem::path path =
      std::filesystem::path(CVARL_SOURCE_DIR) / "assets" / "field_example.xml";
  const std::string xml = field_mjcf(testing::two_robot_spec(), example_real());
  if (std::getenv("CVARL_UPDATE_ASSETS")) write_file_atomic(path, xml);
  EXPECT_EQ(read_text_file(path), xml) << "run with CVARL_UPDATE_ASSETS=1 to refresh " << path;
}

TEST(MujocoAsset, ModelCompilesWithTheSpecsDimensions) {
  const WorldSpec spec = testing::two_robot_spec();
  // No [real] camera entries (paper.toml's, the defaults, have them).
  const MjModelPtr m = compile_mjcf(field_mjcf(spec, testing::neutral_real()));
  const FieldIndex idx = index_field_model(m.get(), 2);
  EXPECT_EQ(m->vis.quality.offsamples, 0);
  EXPECT_EQ(m->vis.quality.shadowsize, 0);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * idx.ball_geom], spec.ball.radius);
  const int panel = mj_name2id(m.get(), mjOBJ_GEOM, "goal_panel");
  ASSERT_GE(panel, 0);
  EXPECT_NEAR(m->geom_pos[3 * panel] - m->geom_size[3 * panel], spec.field.length / 2, 1e-9);
  EXPECT_NEAR(m->geom_size[3 * panel + 1], spec.goal.width / 2, 1e-9);
  EXPECT_NEAR(2 * m->geom_size[3 * panel + 2], spec.goal.height, 1e-9);
  EXPECT_NEAR(m->cam_fovy[idx.robots[0].camera], fovy_degrees(spec.camera.hfov, 160, 120), 1e-4);
  const int body = idx.robots[1].geoms[0];
  EXPECT_NEAR(2 * m->geom_size[3 * body], spec.robots[1].length, 1e-9);
  EXPECT_NEAR(2 * m->geom_size[3 * body + 1], spec.robots[1].width, 1e-9);
  // Without [real] camera entries both cameras are [world.camera]'s.
  for (int r = 0; r < 2; ++r) {
    const int cam = idx.robots[r].camera;
    EXPECT_NEAR(m->cam_pos[3 * cam + 2], spec.camera.mount_height, 1e-9);
    EXPECT_NEAR(m->cam_fovy[cam], fovy_degrees(spec.camera.hfov, 160, 120), 1e-4);
    EXPECT_EQ(idx.robots[r].lens_offset, 0.0);
  }
}

// [real] wall_height sets every field wall (the goal's side walls too),
// standing on the floor; the goal's net box keeps the goal's height.
TEST(MujocoAsset, WallsHaveTheConfiguredHeight) {
  const WorldSpec spec = testing::two_robot_spec();
  for (double h : {0.15, 0.3}) {
    RealSpec real;
    real.wall_height = h;
    const MjModelPtr m = compile_mjcf(field_mjcf(spec, real));
    int walls = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      const char* name = mj_id2name(m.get(), mjOBJ_GEOM, g);
      if (name == nullptr || std::string(name).rfind("wall_", 0) != 0) continue;
      ++walls;
      EXPECT_NEAR(2 * m->geom_size[3 * g + 2], h, 1e-9) << name;
      EXPECT_NEAR(m->geom_pos[3 * g + 2], h / 2, 1e-9) << name;
    }
    EXPECT_EQ(walls, 9);  // back, left, right, the two beside the goal and the 4 corner fillets
    const int net = mj_name2id(m.get(), mjOBJ_GEOM, "goal_back");
    ASSERT_GE(net, 0);
    EXPECT_NEAR(2 * m->geom_size[3 * net + 2], spec.goal.height, 1e-9);
  }
}

// Every wall, net and robot body geom has RealSpec::wall_friction as its
// sliding friction and takes precedence in its contacts. The ball and the
// wheels keep theirs.
TEST(MujocoAsset, WallsAndBodiesHaveTheWallFriction) {
  const WorldSpec spec = testing::two_robot_spec();
  {
    const RealSpec real;
    const double mu = RealSpec::wall_friction;
    const MjModelPtr m = compile_mjcf(field_mjcf(spec, real));
    int hard = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      const char* id = mj_id2name(m.get(), mjOBJ_GEOM, g);
      const std::string name = id ? id : "";
      const bool wall_like = name.rfind("wall_", 0) == 0 || name.rfind("goal_side", 0) == 0 ||
                             name == "goal_back" || name.find("_body") != std::string::npos ||
                             name.find("_marker_") != std::string::npos;
      if (!wall_like) continue;
      ++hard;
      EXPECT_EQ(m->geom_priority[g], 1) << name;
      EXPECT_DOUBLE_EQ(m->geom_friction[3 * g], mu) << name;
      EXPECT_EQ(m->geom_condim[g], 3) << name;
    }
    EXPECT_EQ(hard, 9 + 3 + 2 * 3);  // walls with fillets, nets, two robots' body and markers
    const int ball = mj_name2id(m.get(), mjOBJ_GEOM, "ball");
    ASSERT_GE(ball, 0);
    EXPECT_EQ(m->geom_condim[ball], 6);
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * ball], 0.8);
  }
}

TEST(MujocoAsset, EachRobotsCameraIsMountedAsConfigured) {
  const WorldSpec spec = testing::two_robot_spec();
  const RealSpec real = example_real();
  const std::string xml = field_mjcf(spec, real);
  // The document states each camera's own values...
  EXPECT_NE(xml.find("<camera name=\"r0_cam\" pos=\"0.15 0 0.35\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<camera name=\"r1_cam\" pos=\"0.15 0 0.38\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("fovy=\"" +
                     [] {
                       std::ostringstream s;
                       s.precision(6);
                       s << fovy_degrees(1.1, 160, 120);
                       return s.str();
                     }() +
                     "\" user=\"0.03\""),
            std::string::npos)
      << xml;
  // ...and the compiled model has them.
  const MjModelPtr m = compile_mjcf(xml);
  const FieldIndex idx = index_field_model(m.get(), 2);
  for (int r = 0; r < 2; ++r) {
    SCOPED_TRACE("robot " + std::to_string(r));
    const MountedCamera want = real.camera(spec.camera, r);
    const int cam = idx.robots[r].camera;
    EXPECT_NEAR(m->cam_pos[3 * cam + 0], want.forward, 1e-9);
    EXPECT_NEAR(m->cam_pos[3 * cam + 2], want.mount_height, 1e-9);
    EXPECT_NEAR(m->cam_fovy[cam], fovy_degrees(want.hfov, 160, 120), 1e-4);
    EXPECT_NEAR(idx.robots[r].lens_offset, want.lens_offset, 1e-12);
    double fwd[3], right[3];
    camera_axes(m.get(), cam, fwd, right);
    // Pitched down by the tilt along the heading (+x), no yaw.
    EXPECT_NEAR(std::asin(-fwd[2]), want.tilt, 1e-6);
    EXPECT_NEAR(fwd[1], 0.0, 1e-6);
    // Roll turns the image's right axis (-y without roll) about the optical
    // axis towards the camera's up (sin t, 0, cos t): the right side rises.
    EXPECT_NEAR(right[1], -std::cos(want.roll), 1e-6);
    EXPECT_NEAR(right[2], std::sin(want.roll) * std::cos(want.tilt), 1e-6);
    EXPECT_NEAR(right[0] * fwd[0] + right[1] * fwd[1] + right[2] * fwd[2], 0.0, 1e-9);
  }
  EXPECT_GT(std::abs(m->cam_fovy[idx.robots[0].camera] - m->cam_fovy[idx.robots[1].camera]), 3.0);
}

}  // namespace
}  // namespace cvarl::world
