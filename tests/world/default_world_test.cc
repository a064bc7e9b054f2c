// One default world: configs/paper.toml is the method, and the struct
// defaults of spec.h and real_spec.h (with default_world_spec()'s robots)
// are exactly its values, so that a config without a [world] or [real]
// table runs the paper's world.
#include <gtest/gtest.h>

#include <string>

#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::world {
namespace {

const std::string kPaper = std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml";

TEST(DefaultWorld, PaperTomlsWorldIsTheDefaultWorld) {
  const WorldSpec paper = load_world_spec(kPaper);
  const WorldSpec def = default_world_spec();
  EXPECT_EQ(paper.field, def.field);
  EXPECT_EQ(paper.goal, def.goal);
  EXPECT_EQ(paper.ball, def.ball);
  EXPECT_EQ(paper.camera, def.camera);
  EXPECT_EQ(paper.rewards, def.rewards);
  EXPECT_EQ(paper.referee, def.referee);
  EXPECT_EQ(paper.control_period, def.control_period);
  EXPECT_EQ(paper.substeps, def.substeps);
  EXPECT_EQ(paper.step_limit, def.step_limit);
  EXPECT_EQ(paper.ball_start, def.ball_start);
  ASSERT_EQ(paper.robots.size(), def.robots.size());
  for (size_t i = 0; i < paper.robots.size(); ++i) {
    const RobotSpec &a = paper.robots[i], &b = def.robots[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.role, b.role) << a.name;
    EXPECT_EQ(a.start, b.start) << a.name;
    EXPECT_EQ(a.colour, b.colour) << a.name;
    EXPECT_EQ(a.marker_front, b.marker_front) << a.name;
    EXPECT_EQ(a.marker_back, b.marker_back) << a.name;
    EXPECT_EQ(a, b) << a.name;  // and the body sizes and rates
  }
  // Every member, those named above and any added later.
  EXPECT_TRUE(paper == def);
}

TEST(DefaultWorld, PaperTomlsRealIsTheDefaultReal) {
  const RealSpec paper = real_spec_from_toml(parse_config_file(kPaper), kPaper);
  const RealSpec def;
  EXPECT_EQ(paper.motor_gain, def.motor_gain);
  EXPECT_EQ(paper.steer_offset, def.steer_offset);
  EXPECT_EQ(paper.latency_steps, def.latency_steps);
  EXPECT_EQ(paper.motor_noise, def.motor_noise);
  EXPECT_EQ(paper.stall_steps, def.stall_steps);
  EXPECT_EQ(paper.backoff_steps, def.backoff_steps);
  EXPECT_EQ(paper.backoff_turn, def.backoff_turn);
  EXPECT_EQ(paper.camera_tilt, def.camera_tilt);
  EXPECT_EQ(paper.camera_height, def.camera_height);
  EXPECT_EQ(paper.camera_hfov, def.camera_hfov);
  EXPECT_EQ(paper.camera_roll, def.camera_roll);
  EXPECT_EQ(paper.camera_lens_offset, def.camera_lens_offset);
  EXPECT_EQ(paper.ball_deceleration, def.ball_deceleration);
  EXPECT_EQ(paper.ball_mass, def.ball_mass);
  EXPECT_EQ(paper.kick_speed, def.kick_speed);
  EXPECT_EQ(paper.restitution, def.restitution);
  EXPECT_EQ(paper.wall_height, def.wall_height);
  EXPECT_EQ(paper.timestep, def.timestep);
  EXPECT_EQ(paper.headlight, def.headlight);
  EXPECT_EQ(paper.ambient, def.ambient);
  EXPECT_EQ(paper.top_light, def.top_light);
  EXPECT_EQ(paper.pixel_noise, def.pixel_noise);
  EXPECT_EQ(paper.render_width, def.render_width);
  EXPECT_EQ(paper.render_height, def.render_height);
  EXPECT_EQ(paper.gl, def.gl);
  EXPECT_EQ(paper.physics_kind, def.physics_kind);
  EXPECT_EQ(paper.camera_kind, def.camera_kind);
  EXPECT_TRUE(paper == def);
}

// A config of other tables alone gets paper.toml's world and real world.
TEST(DefaultWorld, AConfigWithoutWorldTablesGetsPaperTomlsWorld) {
  const toml::table root = toml::parse("[sysid]\nmax_lag = 6\n");
  EXPECT_TRUE(world_spec_from_toml(root, "c.toml") == load_world_spec(kPaper));
  EXPECT_TRUE(real_spec_from_toml(root, "c.toml") ==
              real_spec_from_toml(parse_config_file(kPaper), kPaper));
  // A [world] table that sets one key keeps paper.toml's robots and the rest.
  WorldSpec one = world_spec_from_toml(toml::parse("[world]\nstep_limit = 700\n"), "c.toml");
  EXPECT_EQ(one.step_limit, 700);
  one.step_limit = default_world_spec().step_limit;
  EXPECT_TRUE(one == default_world_spec());
}

}  // namespace
}  // namespace cvarl::world
