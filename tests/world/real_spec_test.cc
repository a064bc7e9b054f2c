#include "cvarl/world/real_spec.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// Every value differs from its default, so a key the reader skipped shows.
TEST(RealSpec, ReadsEveryKey) {
  const RealSpec s = parse(R"(
[world]
anything = 1
[real]
motor_gain = [0.9, 1.1]
steer_offset = [0.02, -0.03]
latency_steps = 2
motor_noise = 0.07
stall_steps = 12
backoff_steps = 3
backoff_turn = false
ball_deceleration = 0.6
ball_mass = 0.3
kick_speed = 1.1
timestep = 0.004
wall_height = 0.3
headlight = 0.7
ambient = 1.2
top_light = 0.8
pixel_noise = 3
render_width = 320
render_height = 240
gl = "osmesa"
physics = "kinematic"
camera = "analytic"
camera_tilt = [0.35, 0.45]
camera_height = [0.35, 0.38]
camera_hfov = [1.2, 1]
camera_roll = [0.0, 0.05]
camera_lens_offset = [-0.01, 0.03]
)");
  EXPECT_EQ(s.motor_gain, (std::vector<double>{0.9, 1.1}));
  EXPECT_DOUBLE_EQ(s.offset(1), -0.03);
  EXPECT_DOUBLE_EQ(s.gain(5), 1.0);  // missing entries are neutral
  EXPECT_EQ(s.latency_steps, 2);
  EXPECT_DOUBLE_EQ(s.motor_noise, 0.07);
  EXPECT_EQ(s.stall_steps, 12);
  EXPECT_EQ(s.backoff_steps, 3);
  EXPECT_FALSE(s.backoff_turn);
  EXPECT_DOUBLE_EQ(s.ball_deceleration, 0.6);
  EXPECT_DOUBLE_EQ(s.ball_mass, 0.3);
  EXPECT_DOUBLE_EQ(s.kick_speed, 1.1);
  EXPECT_DOUBLE_EQ(s.timestep, 0.004);
  EXPECT_DOUBLE_EQ(s.wall_height, 0.3);
  EXPECT_DOUBLE_EQ(s.headlight, 0.7);
  EXPECT_DOUBLE_EQ(s.ambient, 1.2);
  EXPECT_DOUBLE_EQ(s.top_light, 0.8);
  EXPECT_DOUBLE_EQ(s.pixel_noise, 3.0);
  EXPECT_EQ(s.render_width, 320);
  EXPECT_EQ(s.render_height, 240);
  EXPECT_EQ(s.gl, GlBackend::OsMesa);
  EXPECT_EQ(s.physics_kind, "kinematic");
  EXPECT_EQ(s.camera_kind, "analytic");
  EXPECT_EQ(s.camera_tilt, (std::vector<double>{0.35, 0.45}));
  EXPECT_EQ(s.camera_height, (std::vector<double>{0.35, 0.38}));
  EXPECT_EQ(s.camera_hfov, (std::vector<double>{1.2, 1.0}));  // an integer entry is a number
  EXPECT_EQ(s.camera_roll, (std::vector<double>{0.0, 0.05}));
  EXPECT_EQ(s.camera_lens_offset, (std::vector<double>{-0.01, 0.03}));
}

TEST(RealSpec, RealBallTakesItsSetKeysElseTheNominal) {
  BallSpec nominal;
  nominal.deceleration = 0.3;
  nominal.kick_speed = 1.4;
  nominal.restitution = 0.6;
  RealSpec s;
  s.ball_deceleration = -1.0;  // every key -1: the nominal ball
  s.kick_speed = -1.0;
  s.restitution = -1.0;
  EXPECT_DOUBLE_EQ(s.ball(nominal).deceleration, 0.3);
  EXPECT_DOUBLE_EQ(s.ball(nominal).kick_speed, 1.4);
  EXPECT_DOUBLE_EQ(s.ball(nominal).restitution, 0.6);
  s.ball_deceleration = 0.5;
  s.kick_speed = 0.0;
  s.restitution = 0.2;
  const BallSpec b = s.ball(nominal);
  EXPECT_DOUBLE_EQ(b.deceleration, 0.5);
  EXPECT_DOUBLE_EQ(b.kick_speed, 0.0);
  EXPECT_DOUBLE_EQ(b.restitution, 0.2);
  EXPECT_DOUBLE_EQ(b.radius, nominal.radius);
}

TEST(RealSpec, MountedCameraTakesEachRobotsEntriesElseTheNominal) {
  CameraSpec nominal;
  nominal.hfov = 1.3;
  nominal.tilt = 0.3;
  nominal.mount_height = 0.4;
  nominal.forward = 0.12;
  RealSpec none;  // no camera entries (the defaults, paper.toml's, have two of each)
  none.camera_tilt.clear();
  none.camera_height.clear();
  none.camera_hfov.clear();
  none.camera_roll.clear();
  none.camera_lens_offset.clear();
  RealSpec s = none;
  s.camera_tilt = {0.35, 0.45};
  s.camera_hfov = {1.1};
  s.camera_roll = {0.0, -0.04};
  s.camera_lens_offset = {0.02};
  const MountedCamera c0 = s.camera(nominal, 0), c1 = s.camera(nominal, 1);
  EXPECT_DOUBLE_EQ(c0.tilt, 0.35);
  EXPECT_DOUBLE_EQ(c1.tilt, 0.45);
  EXPECT_DOUBLE_EQ(c0.hfov, 1.1);
  EXPECT_DOUBLE_EQ(c1.hfov, 1.3);  // missing entry: [world.camera]
  EXPECT_DOUBLE_EQ(c0.mount_height, 0.4);
  EXPECT_DOUBLE_EQ(c1.mount_height, 0.4);
  EXPECT_DOUBLE_EQ(c1.forward, 0.12);
  EXPECT_DOUBLE_EQ(c1.roll, -0.04);
  EXPECT_DOUBLE_EQ(c0.lens_offset, 0.02);
  EXPECT_DOUBLE_EQ(c1.lens_offset, 0.0);  // missing entry: none
  const MountedCamera neutral = none.camera(nominal, 1);
  EXPECT_DOUBLE_EQ(neutral.tilt, 0.3);
  EXPECT_DOUBLE_EQ(neutral.roll, 0.0);
}

// Each bad camera key gives one message naming the file, its line and the key.
TEST(RealSpec, BadCameraKeysNameTheKey) {
  struct Case {
    const char* text;
    const char* want;
  } cases[] = {
      {"[real]\ncamera_tilt = 0.4\n", "cfg.toml:2: real.camera_tilt: expected an array"},
      {"[real]\ncamera_tilt = [0.35, 1.6]\n",
       "cfg.toml:2: real.camera_tilt: entry 2: must be in [-1.5, 1.5], got 1.6"},
      {"[real]\ncamera_height = [0.35, 0]\n",
       "cfg.toml:2: real.camera_height: entry 2: must be in"},
      {"[real]\ncamera_hfov = [1.2, 3.5]\n", "cfg.toml:2: real.camera_hfov: entry 2: must be in"},
      {"[real]\ncamera_hfov = [\"wide\"]\n",
       "cfg.toml:2: real.camera_hfov: entry 1: expected a number"},
      {"[real]\ncamera_roll = [0.0, -0.6]\n", "cfg.toml:2: real.camera_roll: entry 2: must be in"},
      {"[real]\ncamera_roll = [nan]\n", "cfg.toml:2: real.camera_roll: entry 1: must be in"},
      {"[real]\ncamera_lens_offset = [0.3]\n", "cfg.toml:2: real.camera_lens_offset: entry 1"},
      {"[real]\ncamera_lens_offset = true\n", "cfg.toml:2: real.camera_lens_offset: expected"},
      {"[real]\ncamera_pan = [0.1, 0.0]\n", "cfg.toml:2: real.camera_pan: unknown key"},
      // Fixed, not config keys.
      {"[real]\nrender_threads = 2\n", "cfg.toml:2: real.render_threads: unknown key"},
      {"[real]\nwall_friction = 0\n", "cfg.toml:2: real.wall_friction: unknown key"},
  };
  for (const Case& c : cases) {
    const std::string err = error_of(c.text);
    EXPECT_NE(err.find(c.want), std::string::npos) << c.text << " gave: " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
}

// The defaults are paper.toml's [real] (DefaultWorld.PaperTomlsRealIsTheDefaultReal).
TEST(RealSpec, AbsentTableGivesDefaults) {
  const RealSpec s = parse("[world]\nx = 1\n");
  EXPECT_TRUE(s == RealSpec{});
  EXPECT_EQ(s.render_width, 160);
  EXPECT_EQ(s.render_height, 120);
  EXPECT_EQ(s.latency_steps, 1);
  EXPECT_EQ(s.stall_steps, 10);  // the stall reflex
  EXPECT_EQ(s.backoff_steps, 15);
  EXPECT_TRUE(s.backoff_turn);
  EXPECT_EQ(s.motor_gain, (std::vector<double>{0.92, 1.06}));
  EXPECT_EQ(s.gl, GlBackend::Auto);
  EXPECT_EQ(s.physics_kind, "mujoco");
  EXPECT_EQ(s.camera_kind, "rendered");
  EXPECT_EQ(s.ball_deceleration, 0.5);
  EXPECT_EQ(s.restitution, -1.0);  // the simulation's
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
  EXPECT_NE(error_of("[real]\nphysics = \"ode\"\n").find("real.physics: expected \"mujoco\" or"),
            std::string::npos);
  EXPECT_NE(error_of("[real]\ncamera = 1\n").find("real.camera"), std::string::npos);
  EXPECT_NE(error_of("[real]\nheadlight = -1\n").find("real.headlight"), std::string::npos);
  EXPECT_NE(error_of("[real]\nwall_height = 0.01\n").find("real.wall_height"), std::string::npos);
  EXPECT_NE(error_of("[real]\nstall_steps = -1\n").find("real.stall_steps"), std::string::npos);
  EXPECT_NE(error_of("[real]\nbackoff_steps = 0\n").find("real.backoff_steps"), std::string::npos);
  EXPECT_NE(error_of("[real]\nbackoff_turn = 1\n").find("real.backoff_turn: must be true or false"),
            std::string::npos);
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
  // Every per-robot camera array is checked the same way.
  const std::vector<double> three = {0.1, 0.1, 0.1};
  auto with = [&](auto field, const char* key) {
    RealSpec r;
    r.*field = three;
    try {
      check_real_spec(r, w, "cfg.toml");
      ADD_FAILURE() << key << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("cfg.toml: real.") + key +
                                           ": 3 entries for 2 robots"),
                std::string::npos)
          << e.what();
    }
  };
  with(&RealSpec::camera_tilt, "camera_tilt");
  with(&RealSpec::camera_height, "camera_height");
  with(&RealSpec::camera_hfov, "camera_hfov");
  with(&RealSpec::camera_roll, "camera_roll");
  with(&RealSpec::camera_lens_offset, "camera_lens_offset");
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
  // The two real robots' cameras are mounted differently.
  ASSERT_EQ(s.camera_tilt.size(), 2u);
  EXPECT_NE(s.camera_tilt[0], s.camera_tilt[1]);
}

// The program's contract for a bad [real] camera key: exit 2, one line on
// stderr naming the file and the key, no run directory left behind.
TEST(RealSpec, CliRejectsABadCameraKeyWithExitTwo) {
  namespace fs = std::filesystem;
  if (!fs::exists(CVARL_BINARY)) GTEST_SKIP() << CVARL_BINARY << " not built";
  std::ifstream in(std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml");
  std::stringstream paper;
  paper << in.rdbuf();
  const fs::path dir = fs::temp_directory_path() / ("cvarl_real_spec_" + std::to_string(getpid()));
  fs::create_directories(dir);
  struct Case {
    std::string line, names;
  } cases[] = {{"camera_tilt = [0.35, 2.0]", "real.camera_tilt: entry 2: must be in"},
               {"camera_hfov = [1.2, 1.1, 1.0]", "real.camera_hfov: 3 entries for 2 robots"},
               {"camera_roll = \"level\"", "real.camera_roll: expected an array"}};
  for (const Case& c : cases) {
    // paper.toml's own line for the key is replaced, or the line added.
    std::string text = paper.str();
    const size_t real = text.find("\n[real]\n");
    ASSERT_NE(real, std::string::npos);
    const std::string key = "\n" + c.line.substr(0, c.line.find(' ')) + " = ";
    if (const size_t at = text.find(key, real); at != std::string::npos) {
      text.replace(at + 1, text.find('\n', at + 1) - at - 1, c.line);
    } else {
      text.insert(real + 8, c.line + "\n");
    }
    const fs::path cfg = dir / "bad.toml", out = dir / "run", err = dir / "stderr.txt";
    std::ofstream(cfg) << text;
    fs::remove_all(out);
    const std::string cmd = std::string(CVARL_BINARY) + " -q run --config " + cfg.string() +
                            " --seed 1 --out " + out.string() + " --no-report > /dev/null 2> " +
                            err.string();
    const int status = std::system(cmd.c_str());
    std::ifstream e(err);
    std::stringstream msg;
    msg << e.rdbuf();
    const std::string m = msg.str();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << c.line << ": " << m;
    EXPECT_EQ(std::count(m.begin(), m.end(), '\n'), 1) << m;
    EXPECT_NE(m.find("bad.toml"), std::string::npos) << m;
    EXPECT_NE(m.find(c.names), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(out)) << c.line;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cvarl::world
