// assets/field_example.xml is the generator's output for the two-robot test
// world, kept so the model can be read (and opened in MuJoCo's viewer)
// without running cvarl. Regenerate with CVARL_UPDATE_ASSETS=1.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "cvarl/core/atomic_file.h"
#include "cvarl/world/mujoco_mjcf.h"
#include "cvarl/world/mujoco_model.h"
#include "vision/real_fixture.h"

namespace cvarl::world {
namespace {

TEST(MujocoAsset, ExampleModelIsTheGeneratorsOutput) {
  const std::filesystem::path path =
      std::filesystem::path(CVARL_SOURCE_DIR) / "assets" / "field_example.xml";
  const std::string xml = field_mjcf(testing::two_robot_spec(), RealSpec{});
  if (std::getenv("CVARL_UPDATE_ASSETS")) write_file_atomic(path, xml);
  EXPECT_EQ(read_text_file(path), xml) << "run with CVARL_UPDATE_ASSETS=1 to refresh " << path;
}

TEST(MujocoAsset, ModelCompilesWithTheSpecsDimensions) {
  const WorldSpec spec = testing::two_robot_spec();
  const MjModelPtr m = compile_mjcf(field_mjcf(spec, RealSpec{}));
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
}

}  // namespace
}  // namespace cvarl::world
