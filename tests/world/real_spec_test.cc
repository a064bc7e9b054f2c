#include "cvarl/world/real_spec.h"

#include <gtest/gtest.h>

#include <string>

#include "cvarl/core/error.h"

namespace cvarl::world {
namespace {

RealSpec parse(const std::string& text) {
  const toml::table root = toml::parse(text);
  return real_spec_from_toml(root, "cfg.toml");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RealSpec, ReadsEveryKey) {
  const RealSpec s = parse(R"(
[world]
anything = 1
[real]
motor_gain = [0.9, 1.1]
steer_offset = [0.02, -0.03]
latency_steps = 2
motor_noise = 0.05
ball_deceleration = 0.5
ball_mass = 0.3
kick_speed = 1.1
timestep = 0.004
headlight = 0.7
ambient = 1.2
top_light = 0.8
pixel_noise = 4
render_width = 320
render_height = 240
gl = "osmesa"
)");
  EXPECT_EQ(s.motor_gain, (std::vector<double>{0.9, 1.1}));
  EXPECT_DOUBLE_EQ(s.offset(1), -0.03);
  EXPECT_DOUBLE_EQ(s.gain(5), 1.0);  // missing entries are neutral
  EXPECT_EQ(s.latency_steps, 2);
  EXPECT_DOUBLE_EQ(s.motor_noise, 0.05);
  EXPECT_DOUBLE_EQ(s.ball_deceleration, 0.5);
  EXPECT_DOUBLE_EQ(s.ball_mass, 0.3);
  EXPECT_DOUBLE_EQ(s.kick_speed, 1.1);
  EXPECT_DOUBLE_EQ(s.timestep, 0.004);
  EXPECT_DOUBLE_EQ(s.headlight, 0.7);
  EXPECT_DOUBLE_EQ(s.ambient, 1.2);
  EXPECT_DOUBLE_EQ(s.top_light, 0.8);
  EXPECT_DOUBLE_EQ(s.pixel_noise, 4.0);
  EXPECT_EQ(s.render_width, 320);
  EXPECT_EQ(s.render_height, 240);
  EXPECT_EQ(s.gl, GlBackend::OsMesa);
}

TEST(RealSpec, AbsentTableGivesDefaults) {
  const RealSpec s = parse("[world]\nx = 1\n");
  EXPECT_EQ(s.render_width, 160);
  EXPECT_EQ(s.render_height, 120);
  EXPECT_EQ(s.latency_steps, 0);
  EXPECT_EQ(s.gl, GlBackend::Auto);
  EXPECT_LT(s.ball_deceleration, 0);  // the simulation's
}

TEST(RealSpec, BadKeysAndValuesNameTheKey) {
  EXPECT_NE(error_of("[real]\nlatency = 1\n").find("real.latency: unknown key"), std::string::npos);
  EXPECT_NE(error_of("[real]\nlatency_steps = 1.5\n").find("real.latency_steps"),
            std::string::npos);
  EXPECT_NE(error_of("[real]\nlatency_steps = 99\n").find("real.latency_steps"), std::string::npos);
  EXPECT_NE(error_of("[real]\nmotor_gain = 1.0\n").find("real.motor_gain"), std::string::npos);
  EXPECT_NE(error_of("[real]\nmotor_gain = [1.0, \"x\"]\n").find("real.motor_gain"),
            std::string::npos);
  EXPECT_NE(error_of("[real]\ngl = \"vulkan\"\n").find("real.gl"), std::string::npos);
  EXPECT_NE(error_of("[real]\nheadlight = -1\n").find("real.headlight"), std::string::npos);
  EXPECT_NE(error_of("real = 3\n").find("real"), std::string::npos);
  EXPECT_NE(error_of("[real]\nbogus = 1\n").find("cfg.toml:2: real.bogus"), std::string::npos);
}

TEST(RealSpec, PerRobotArraysMayNotExceedTheRobots) {
  RealSpec s;
  WorldSpec w;
  w.robots.resize(2);
  s.motor_gain = {1.0, 1.0};
  EXPECT_NO_THROW(check_real_spec(s, w, "cfg.toml"));
  s.steer_offset = {0.0, 0.0, 0.1};
  try {
    check_real_spec(s, w, "cfg.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("real.steer_offset: 3 entries for 2 robots"),
              std::string::npos);
  }
}

TEST(RealSpec, GlBackendNames) {
  EXPECT_EQ(parse_gl_backend("egl", "x"), GlBackend::Egl);
  EXPECT_STREQ(gl_backend_name(GlBackend::OsMesa), "osmesa");
  EXPECT_THROW(parse_gl_backend("EGL", "x"), InputError);
}

}  // namespace
}  // namespace cvarl::world

namespace cvarl::world {
namespace {

TEST(RealSpec, PaperConfigSectionParses) {
  const toml::table root = toml::parse_file(std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml");
  const RealSpec s = real_spec_from_toml(root, "configs/paper.toml");
  EXPECT_EQ(s.render_width, 160);
  EXPECT_EQ(s.render_height, 120);
  EXPECT_EQ(s.motor_gain.size(), 2u);
  EXPECT_GE(s.ball_deceleration, 0.0);
}

}  // namespace
}  // namespace cvarl::world
