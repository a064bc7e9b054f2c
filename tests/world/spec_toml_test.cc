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
  EXPECT_NE(
      error_of("[world.field]\nlength = \"long\"\n").find("world.field.length: must be a number"),
      std::string::npos);
  EXPECT_NE(error_of("[world.camera]\nwidth = 160.5\n").find("world.camera.width"),
            std::string::npos);
  EXPECT_NE(
      error_of("[world.rewards]\ncollision = -1e7\n").find("world.rewards.collision: must be in"),
      std::string::npos);
}

// configs/paper.toml is the method: the experiments measured and not
// adopted have no keys.
TEST(SpecToml, OptionsThatAreNotTheMethodAreUnknownKeys) {
  for (const auto& [text, key] : {
           std::pair{"[world]\nlatency_steps = 1\n", "world.latency_steps"},
           {"[world.variation]\nkick_speed = 0.3\n", "world.variation"},
           {"[world.field]\nwall_stall_angle = 0.785\n", "world.field.wall_stall_angle"},
           {"[world.field]\ncorner_segments = 3\n", "world.field.corner_segments"},
           {"[world.ball]\nsolid = true\n", "world.ball.solid"},
           {"[world.rewards]\nwall = -0.01\n", "world.rewards.wall"},
           {"[world.referee]\ngoal_line_out = true\n", "world.referee.goal_line_out"},
           {"[world.camera]\ndropout = 0.1\n", "world.camera.dropout"},
       }) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(std::string("unknown key ") + key), std::string::npos) << text << " -> " << e;
  }
}

// A world takes any robots with a known role (the experiment asks for its
// passer and shooter: tests/experiment/config_test.cc).
TEST(SpecToml, RobotsNeedAKnownRole) {
  const std::string only_shooter =
      "[[world.robots]]\nname = \"a\"\nrole = \"shooter\"\nstart = { x = 0.5, y = 0, theta = 0 }\n";
  EXPECT_EQ(error_of(only_shooter), "");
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

}  // namespace
}  // namespace cvarl::world
