#include "cvarl/world/spec_toml.h"

#include <gtest/gtest.h>

#include <string>

#include "cvarl/core/error.h"

namespace cvarl::world {
namespace {

std::string error_of(const std::string& text) {
  try {
    world_spec_from_toml(toml::parse(std::string_view(text), std::string_view("x.toml")), "x.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SpecToml, PaperConfigLoads) {
  const WorldSpec s = load_world_spec(std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml");
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].name, "passer");
  EXPECT_EQ(s.robots[0].role, Role::Passer);
  EXPECT_EQ(s.robots[1].role, Role::Shooter);
  EXPECT_DOUBLE_EQ(s.field.length, 4.0);
  EXPECT_DOUBLE_EQ(s.control_period, 0.1);
  EXPECT_DOUBLE_EQ(s.robots[1].start.x_min, -0.5);
  EXPECT_DOUBLE_EQ(s.ball_start.x_max, 0.95);
  EXPECT_EQ(s.camera.width, 160);
}

TEST(SpecToml, OtherTopLevelTablesAreIgnored) {
  EXPECT_EQ(error_of("[learn]\nanything = 1\n[world.ball]\nradius = 0.1\n"), "");
}

TEST(SpecToml, UnknownKeyInsideWorldIsNamed) {
  const std::string e = error_of("[world.ball]\nradus = 0.1\n");
  EXPECT_NE(e.find("unknown key world.ball.radus"), std::string::npos) << e;
  EXPECT_NE(e.find("x.toml:2"), std::string::npos) << e;
  EXPECT_NE(error_of("[world]\nstep_limt = 3\n").find("world.step_limt"), std::string::npos);
}

TEST(SpecToml, BadValuesAreNamed) {
  EXPECT_NE(error_of("[world.ball]\nradius = -0.1\n").find("world.ball.radius"), std::string::npos);
  EXPECT_NE(error_of("[world.camera]\nhfov = 3.5\n").find("world.camera.hfov"), std::string::npos);
  EXPECT_NE(error_of("[world]\nstep_limit = 0\n").find("world.step_limit"), std::string::npos);
  EXPECT_NE(error_of("[world]\nlatency_steps = 6\n").find("world.latency_steps: must be in [0, 5]"),
            std::string::npos);
  EXPECT_NE(error_of("[world.field]\nwall_stall_angle = 1.6\n")
                .find("world.field.wall_stall_angle: must be in [0, pi/2)"),
            std::string::npos);
  EXPECT_NE(error_of("[world.field]\nwall_stall_angle = -0.1\n").find("wall_stall_angle"),
            std::string::npos);
  EXPECT_NE(
      error_of("[world.field]\nlength = \"long\"\n").find("world.field.length: must be a number"),
      std::string::npos);
  EXPECT_NE(error_of("[world.camera]\nwidth = 160.5\n").find("world.camera.width"),
            std::string::npos);
  EXPECT_NE(error_of("[world.referee]\ngoal_line_out = 1\n")
                .find("world.referee.goal_line_out: must be true or false"),
            std::string::npos);
}

TEST(SpecToml, GoalLineOutIsReadAndDefaultsToTrue) {
  const WorldSpec on = world_spec_from_toml(toml::parse("[world.ball]\nradius = 0.1\n"), "x");
  EXPECT_TRUE(on.referee.goal_line_out);
  const WorldSpec off =
      world_spec_from_toml(toml::parse("[world.referee]\ngoal_line_out = false\n"), "x");
  EXPECT_FALSE(off.referee.goal_line_out);
}

TEST(SpecToml, TheWallRewardIsReadDefaultsToNoneAndIsBounded) {
  EXPECT_EQ(world_spec_from_toml(toml::parse("[world.ball]\nradius = 0.1\n"), "x").rewards.wall,
            0.0);
  EXPECT_EQ(world_spec_from_toml(toml::parse("[world.rewards]\nwall = -0.01\n"), "x").rewards.wall,
            -0.01);
  EXPECT_NE(error_of("[world.rewards]\nwall = -1e7\n").find("world.rewards.wall: must be in"),
            std::string::npos);
}

TEST(SpecToml, RobotsNeedAPasserAndAShooter) {
  const std::string only_shooter =
      "[[world.robots]]\nname = \"a\"\nrole = \"shooter\"\nstart = { x = 0.5, y = 0, theta = 0 }\n";
  EXPECT_NE(error_of(only_shooter).find("passer"), std::string::npos);
  const std::string bad_role =
      "[[world.robots]]\nname = \"a\"\nrole = \"goalie\"\nstart = { x = 0.5, y = 0 }\n";
  EXPECT_NE(error_of(bad_role).find("world.robots[0].role"), std::string::npos);
  const std::string typo =
      "[[world.robots]]\nname = \"a\"\nrole = \"passer\"\nstart = { x = 0.5, y = 0, thetta = 1 }\n";
  EXPECT_NE(error_of(typo).find("unknown key world.robots[0].start.thetta"), std::string::npos);
}

TEST(SpecToml, SyntaxErrorNamesFileAndLine) {
  const std::string path = testing::TempDir() + "/broken.toml";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("[world]\n\nstep_limit = = 3\n", f);
  std::fclose(f);
  try {
    load_world_spec(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.toml:3"), std::string::npos) << e.what();
  }
}

// [world.variation] (docs/world.md, "Varied physics").
TEST(SpecToml, VariationKeysAreReadAndBoundsAreNamed) {
  auto parse = [](const std::string& text) {
    return world_spec_from_toml(toml::parse(std::string_view(text), std::string_view("v.toml")),
                                "v.toml");
  };
  const WorldSpec s = parse(
      "[world.variation]\ndeceleration = 0.5\nkick_speed = 0.3\nrestitution = 0.2\n"
      "motor_gain = 0.1\nsteer_offset = 0.04\nlatency_steps = 1\nvalidation = true\n");
  EXPECT_DOUBLE_EQ(s.variation.deceleration, 0.5);
  EXPECT_DOUBLE_EQ(s.variation.kick_speed, 0.3);
  EXPECT_DOUBLE_EQ(s.variation.restitution, 0.2);
  EXPECT_DOUBLE_EQ(s.variation.motor_gain, 0.1);
  EXPECT_DOUBLE_EQ(s.variation.steer_offset, 0.04);
  EXPECT_EQ(s.variation.latency_steps, 1);
  EXPECT_TRUE(s.variation.validation);
  EXPECT_TRUE(s.variation.learning);
  EXPECT_FALSE(parse("[world]\n").variation.any());
  EXPECT_FALSE(
      parse("[world.variation]\nvalidation = true\nlearning = false\n").variation.learning);
  EXPECT_NE(error_of("[world.variation]\nlatency_steps = 1\nlearning = false\n")
                .find("world.variation.learning: false varies nothing unless"),
            std::string::npos);
  EXPECT_NE(error_of("[world.variation]\nmotor_gain = 1.0\n")
                .find("world.variation.motor_gain: must be in [0, 1)"),
            std::string::npos);
  EXPECT_NE(error_of("[world.variation]\nlatency_steps = 6\n").find("variation.latency_steps"),
            std::string::npos);
  EXPECT_NE(error_of("[world.variation]\nsteer_offset = -0.1\n").find("variation.steer_offset"),
            std::string::npos);
  EXPECT_NE(error_of("[world.variation]\nkick = 0.1\n").find("world.variation.kick"),
            std::string::npos);
}

}  // namespace
}  // namespace cvarl::world
