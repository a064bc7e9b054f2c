// Strict parsing of the [real] table into a RealSpec (docs/real.md lists
// every key with its meaning and range).
#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/core/toml_reader.h"
#include "cvarl/world/real_spec.h"

namespace cvarl::world {
namespace {

constexpr const char* kPerRobot = "one per robot";

// A string that must be `a` or `b`.
std::string choice(TomlReader& r, const std::string& key, const std::string& def, const char* a,
                   const char* b) {
  const std::string v = r.string(key, def, {});
  if (v != a && v != b) {
    r.fail(key,
           std::string("expected \"") + a + "\" or \"" + b + "\", got \"" + printable(v) + "\"");
  }
  return v;
}

}  // namespace

GlBackend parse_gl_backend(const std::string& name, const std::string& what) {
  if (name == "auto") return GlBackend::Auto;
  if (name == "egl") return GlBackend::Egl;
  if (name == "osmesa") return GlBackend::OsMesa;
  throw InputError(what + ": expected \"auto\", \"egl\" or \"osmesa\", got \"" + printable(name) +
                   "\"");
}

const char* gl_backend_name(GlBackend backend) {
  switch (backend) {
    case GlBackend::Egl:
      return "egl";
    case GlBackend::OsMesa:
      return "osmesa";
    case GlBackend::Auto:
      break;
  }
  return "auto";
}

BallSpec RealSpec::ball(const BallSpec& nominal) const {
  BallSpec b = nominal;
  if (ball_deceleration >= 0) b.deceleration = ball_deceleration;
  if (kick_speed >= 0) b.kick_speed = kick_speed;
  if (restitution >= 0) b.restitution = restitution;
  return b;
}

MountedCamera RealSpec::camera(const CameraSpec& nominal, int robot) const {
  auto pick = [robot](const std::vector<double>& v, double def) {
    return robot >= 0 && robot < static_cast<int>(v.size()) ? v[static_cast<size_t>(robot)] : def;
  };
  MountedCamera c;
  c.hfov = pick(camera_hfov, nominal.hfov);
  c.tilt = pick(camera_tilt, nominal.tilt);
  c.mount_height = pick(camera_height, nominal.mount_height);
  c.forward = nominal.forward;
  c.roll = pick(camera_roll, 0.0);
  c.lens_offset = pick(camera_lens_offset, 0.0);
  return c;
}

void check_real_spec(const RealSpec& real, const WorldSpec& world, const std::string& source) {
  const size_t n = world.robots.size();
  auto check = [&](const std::vector<double>& v, const char* key) {
    if (v.size() > n) {
      throw InputError(source + ": real." + key + ": " + std::to_string(v.size()) +
                       " entries for " + std::to_string(n) + " robots");
    }
  };
  check(real.motor_gain, "motor_gain");
  check(real.steer_offset, "steer_offset");
  check(real.camera_tilt, "camera_tilt");
  check(real.camera_height, "camera_height");
  check(real.camera_hfov, "camera_hfov");
  check(real.camera_roll, "camera_roll");
  check(real.camera_lens_offset, "camera_lens_offset");
}

RealSpec real_spec_from_toml(const toml::table& root, const std::string& source) {
  const toml::node* node = root.get("real");
  const toml::table* table = node ? node->as_table() : nullptr;
  if (node && !table) throw InputError(source + ": real: expected a table [real]");
  TomlReader r(table, source, "real", TomlReader::UnknownKey::Trailing);
  RealSpec s;
  s.motor_gain = r.numbers("motor_gain", s.motor_gain, 0.1, 3.0, kPerRobot);
  s.steer_offset = r.numbers("steer_offset", s.steer_offset, -0.5, 0.5, kPerRobot);
  // Camera mounts: ranges of what a camera can be, not of what is plausible
  // (docs/real.md gives manufacturing tolerances).
  s.camera_tilt = r.numbers("camera_tilt", s.camera_tilt, -1.5, 1.5, kPerRobot);
  s.camera_height = r.numbers("camera_height", s.camera_height, 0.01, 5.0, kPerRobot);
  s.camera_hfov = r.numbers("camera_hfov", s.camera_hfov, 0.1, 3.0, kPerRobot);
  s.camera_roll = r.numbers("camera_roll", s.camera_roll, -0.5, 0.5, kPerRobot);
  s.camera_lens_offset =
      r.numbers("camera_lens_offset", s.camera_lens_offset, -0.25, 0.25, kPerRobot);
  s.latency_steps = r.integer("latency_steps", s.latency_steps, 0, 10);
  s.motor_noise = r.number("motor_noise", s.motor_noise, 0.0, 1.0);
  s.stall_steps = r.integer("stall_steps", s.stall_steps, 0, 1000);
  s.backoff_steps = r.integer("backoff_steps", s.backoff_steps, 1, 100);
  r.read("backoff_turn", s.backoff_turn);
  s.ball_deceleration = r.number("ball_deceleration", s.ball_deceleration, -1.0, 10.0);
  if (s.ball_deceleration < 0 && s.ball_deceleration != -1.0) {
    r.fail("ball_deceleration", "must be >= 0 (or -1 for the simulation's value)");
  }
  s.ball_mass = r.number("ball_mass", s.ball_mass, 0.01, 10.0);
  s.kick_speed = r.number("kick_speed", s.kick_speed, -1.0, 10.0);
  if (s.kick_speed < 0 && s.kick_speed != -1.0) {
    r.fail("kick_speed", "must be >= 0 (or -1 for the simulation's value)");
  }
  s.restitution = r.number("restitution", s.restitution, -1.0, 1.0);
  if (s.restitution < 0 && s.restitution != -1.0) {
    r.fail("restitution", "must be in [0, 1] (or -1 for the simulation's value)");
  }
  s.timestep = r.number("timestep", s.timestep, 0.0005, 0.02);
  s.wall_height = r.number("wall_height", s.wall_height, 0.05, 2.0);
  s.headlight = r.number("headlight", s.headlight, 0.0, 3.0);
  s.ambient = r.number("ambient", s.ambient, 0.0, 3.0);
  s.top_light = r.number("top_light", s.top_light, 0.0, 3.0);
  s.pixel_noise = r.number("pixel_noise", s.pixel_noise, 0.0, 100.0);
  s.render_width = r.integer("render_width", s.render_width, 16, 4096);
  s.render_height = r.integer("render_height", s.render_height, 16, 4096);
  s.physics_kind = choice(r, "physics", s.physics_kind, "mujoco", "kinematic");
  s.camera_kind = choice(r, "camera", s.camera_kind, "rendered", "analytic");
  const std::string gl = r.string("gl", gl_backend_name(s.gl), {});
  try {
    s.gl = parse_gl_backend(gl, source + ": real.gl");
  } catch (const InputError&) {
    r.fail("gl", "expected \"auto\", \"egl\" or \"osmesa\", got \"" + printable(gl) + "\"");
  }
  r.finish();
  return s;
}

}  // namespace cvarl::world
