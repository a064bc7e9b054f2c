#include "cvarl/world/spec_toml.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/core/toml_reader.h"

namespace cvarl::world {

namespace {

void read_region(TomlReader& parent, const char* key, Region& r) {
  const toml::table* t = parent.table(key);
  if (t == nullptr) return;
  TomlReader rd(t, parent.source(), parent.key_path(key));
  rd.range("x", r.x_min, r.x_max);
  rd.range("y", r.y_min, r.y_max);
  rd.range("theta", r.theta_min, r.theta_max);
  rd.finish();
}

void read_robot(const toml::table& t, const std::string& path, const std::string& source,
                RobotSpec& r) {
  TomlReader rd(&t, source, path);
  if (!rd.has("name")) rd.fail("name", "is required");
  rd.read("name", r.name);
  if (!rd.has("role")) rd.fail("role", "is required (\"passer\", \"shooter\" or \"goalkeeper\")");
  std::string role;
  rd.read("role", role);
  bool known = false;
  for (Role k : {Role::Passer, Role::Shooter, Role::Goalkeeper}) {
    if (role == role_name(k)) r.role = k, known = true;
  }
  if (!known) {
    rd.fail("role",
            "must be \"passer\", \"shooter\" or \"goalkeeper\", not \"" + printable(role) + "\"");
  }
  rd.read("length", r.length);
  rd.read("width", r.width);
  rd.read("height", r.height);
  rd.read("wheelbase", r.wheelbase);
  rd.read("top_speed", r.top_speed);
  rd.read("steer_limit", r.steer_limit);
  rd.read("accel", r.accel);
  rd.read("steer_rate", r.steer_rate);
  rd.colour("colour", r.colour);
  rd.colour("marker_front", r.marker_front);
  rd.colour("marker_back", r.marker_back);
  if (!rd.has("start")) rd.fail("start", "is required (a table with x, y, theta ranges)");
  read_region(rd, "start", r.start);
  rd.finish();
}

void read_world(TomlReader& w, WorldSpec& s) {
  if (const toml::table* t = w.table("field")) {
    TomlReader rd(t, w.source(), w.key_path("field"));
    rd.read("length", s.field.length);
    rd.read("width", s.field.width);
    rd.read("corner_fillet", s.field.corner_fillet);
    rd.finish();
  }
  if (const toml::table* t = w.table("goal")) {
    TomlReader rd(t, w.source(), w.key_path("goal"));
    rd.read("width", s.goal.width);
    rd.read("height", s.goal.height);
    rd.read("depth", s.goal.depth);
    rd.colour("colour", s.goal.colour);
    rd.finish();
  }
  if (const toml::table* t = w.table("ball")) {
    TomlReader rd(t, w.source(), w.key_path("ball"));
    rd.read("radius", s.ball.radius);
    rd.read("deceleration", s.ball.deceleration);
    rd.read("restitution", s.ball.restitution);
    rd.read("kick_speed", s.ball.kick_speed);
    rd.colour("colour", s.ball.colour);
    rd.finish();
  }
  if (const toml::table* t = w.table("camera")) {
    TomlReader rd(t, w.source(), w.key_path("camera"));
    CameraSpec& c = s.camera;
    rd.read("hfov", c.hfov);
    rd.read("width", c.width);
    rd.read("height", c.height);
    rd.read("mount_height", c.mount_height);
    rd.read("tilt", c.tilt);
    rd.read("forward", c.forward);
    rd.read("noise_std", c.noise_std);
    rd.read("min_pixels", c.min_pixels);
    rd.finish();
  }
  if (const toml::table* t = w.table("rewards")) {
    TomlReader rd(t, w.source(), w.key_path("rewards"));
    rd.read("goal", s.rewards.goal);
    rd.read("pass", s.rewards.pass);
    rd.read("collision", s.rewards.collision);
    rd.finish();
  }
  if (const toml::table* t = w.table("referee")) {
    TomlReader rd(t, w.source(), w.key_path("referee"));
    rd.read("pass_reach", s.referee.pass_reach);
    rd.finish();
  }
  if (const toml::array* a = w.array("robots")) {
    s.robots.clear();
    for (size_t i = 0; i < a->size(); ++i) {
      const std::string path = w.key_path("robots") + "[" + std::to_string(i) + "]";
      const toml::table* t = (*a)[i].as_table();
      if (t == nullptr) throw InputError(w.source() + ": " + path + ": must be a table");
      RobotSpec r;
      read_robot(*t, path, w.source(), r);
      s.robots.push_back(r);
    }
  }
  w.read("control_period", s.control_period);
  w.read("substeps", s.substeps);
  w.read("step_limit", s.step_limit);
  if (w.has("ball_start")) read_region(w, "ball_start", s.ball_start);
  w.finish();
}

[[noreturn]] void bad(const std::string& source, const std::string& key, const std::string& why) {
  throw InputError(source + ": world." + key + ": " + why);
}

// Lengths, speeds and rates beyond this are typos (a field of 1e300 m
// overflows the physics); the paper's field is 4 m long.
constexpr double kMaxMagnitude = 1e6;
constexpr int kMaxSubsteps = 10000;
constexpr int kMaxStepLimit = 10000000;
// Robots a field takes (each needs its own start region inside it).
constexpr int kMaxRobots = 6;
constexpr int kMaxImageSide = 16384;

void positive(const std::string& source, const std::string& key, double v) {
  if (!(v > 0)) bad(source, key, "must be > 0");
  if (!(v <= kMaxMagnitude)) bad(source, key, "must be at most 1e6");
}

void bounded(const std::string& source, const std::string& key, double v) {
  if (!(std::abs(v) <= kMaxMagnitude)) bad(source, key, "must be in [-1e6, 1e6]");
}

void non_negative(const std::string& source, const std::string& key, double v) {
  if (!(v >= 0)) bad(source, key, "must be >= 0");
  if (!(v <= kMaxMagnitude)) bad(source, key, "must be at most 1e6");
}

}  // namespace

WorldSpec default_world_spec() {
  WorldSpec s;
  RobotSpec passer;
  passer.name = "passer";
  passer.role = Role::Passer;
  passer.start = {1.15, 1.4, 0.75, 1.0, -2.9, -2.4};
  RobotSpec shooter;
  shooter.name = "shooter";
  shooter.role = Role::Shooter;
  shooter.colour = {0.2, 0.2, 0.2};
  shooter.start = {-0.5, -0.1, -0.3, 0.3, -0.3, 0.3};
  s.robots = {passer, shooter};
  return s;
}

void validate_world_spec(const WorldSpec& s, const std::string& src) {
  positive(src, "field.length", s.field.length);
  positive(src, "field.width", s.field.width);
  positive(src, "goal.width", s.goal.width);
  if (s.goal.width >= s.field.width) bad(src, "goal.width", "must be smaller than field.width");
  // The goal-line fillets end at the goal posts at most.
  const double max_fillet = std::min(0.5 * s.field.length, 0.5 * (s.field.width - s.goal.width));
  if (!(s.field.corner_fillet >= 0 && s.field.corner_fillet <= max_fillet))
    bad(src, "field.corner_fillet",
        fmt::format("must be in [0, {:g}] (half the length, and the goal-line wall beside the "
                    "mouth)",
                    max_fillet));
  positive(src, "goal.height", s.goal.height);
  non_negative(src, "goal.depth", s.goal.depth);
  positive(src, "ball.radius", s.ball.radius);
  if (2 * s.ball.radius >= s.goal.width) bad(src, "ball.radius", "ball does not fit the goal");
  if (s.goal.depth > 0 && s.goal.depth < 2 * s.ball.radius)
    bad(src, "goal.depth", "must be 0 or at least the ball's diameter");
  non_negative(src, "ball.deceleration", s.ball.deceleration);
  if (!(s.ball.restitution >= 0 && s.ball.restitution <= 1))
    bad(src, "ball.restitution", "must be in [0, 1]");
  non_negative(src, "ball.kick_speed", s.ball.kick_speed);
  const CameraSpec& c = s.camera;
  if (!(c.hfov > 0 && c.hfov < std::numbers::pi)) bad(src, "camera.hfov", "must be in (0, pi)");
  if (c.width <= 0 || c.width > kMaxImageSide)
    bad(src, "camera.width", "must be in [1, " + std::to_string(kMaxImageSide) + "]");
  if (c.height <= 0 || c.height > kMaxImageSide)
    bad(src, "camera.height", "must be in [1, " + std::to_string(kMaxImageSide) + "]");
  positive(src, "camera.mount_height", c.mount_height);
  if (!(std::abs(c.tilt) < 0.5 * std::numbers::pi))
    bad(src, "camera.tilt", "must be in (-pi/2, pi/2)");
  non_negative(src, "camera.noise_std", c.noise_std);
  non_negative(src, "camera.min_pixels", c.min_pixels);
  bounded(src, "camera.forward", c.forward);
  non_negative(src, "referee.pass_reach", s.referee.pass_reach);
  // Rewards feed the Q tables: a reward of 1e300 would overflow them.
  bounded(src, "rewards.goal", s.rewards.goal);
  bounded(src, "rewards.pass", s.rewards.pass);
  bounded(src, "rewards.collision", s.rewards.collision);
  positive(src, "control_period", s.control_period);
  // Upper bounds keep a typo from turning a run into a hang or an
  // allocation of gigabytes: far beyond any useful value, far below trouble.
  if (s.substeps <= 0 || s.substeps > kMaxSubsteps)
    bad(src, "substeps", "must be in [1, " + std::to_string(kMaxSubsteps) + "]");
  if (s.step_limit <= 0 || s.step_limit > kMaxStepLimit)
    bad(src, "step_limit", "must be in [1, " + std::to_string(kMaxStepLimit) + "]");
  if (s.robots.empty()) bad(src, "robots", "needs at least one robot");
  if (s.robots.size() > static_cast<size_t>(kMaxRobots))
    bad(src, "robots", "at most " + std::to_string(kMaxRobots) + " robots fit the field");
  const double hx = 0.5 * s.field.length;
  const double hy = 0.5 * s.field.width;
  auto check_region = [&](const std::string& key, const Region& r) {
    if (r.x_min > r.x_max || r.y_min > r.y_max || r.theta_min > r.theta_max)
      bad(src, key, "min must not exceed max");
    if (r.x_min < -hx || r.x_max > hx || r.y_min < -hy || r.y_max > hy)
      bad(src, key, "must lie inside the field");
    if (r.theta_min < -2 * std::numbers::pi || r.theta_max > 2 * std::numbers::pi)
      bad(src, key + ".theta", "must lie in [-2 pi, 2 pi]");
  };
  check_region("ball_start", s.ball_start);
  std::set<std::string> names;
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    const std::string k = "robots[" + std::to_string(i) + "].";
    if (r.name.empty()) bad(src, k + "name", "must not be empty");
    if (r.name == "ball" || r.name == "goal")
      bad(src, k + "name", "\"" + r.name + "\" is reserved");
    // Names become CSV column prefixes and JSON keys.
    if (r.name.find_first_of(".,\" \t") != std::string::npos ||
        std::any_of(r.name.begin(), r.name.end(),
                    [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f; }))
      bad(src, k + "name", "must not contain '.', ',', quotes, spaces or control characters");
    if (!names.insert(r.name).second)
      bad(src, k + "name", "\"" + printable(r.name) + "\" is used twice");
    positive(src, k + "length", r.length);
    positive(src, k + "width", r.width);
    positive(src, k + "height", r.height);
    positive(src, k + "wheelbase", r.wheelbase);
    if (r.wheelbase > r.length) bad(src, k + "wheelbase", "must not exceed the body length");
    // A goalkeeper's top speed is the environment's complexity: 0 stands.
    if (r.role == Role::Goalkeeper)
      non_negative(src, k + "top_speed", r.top_speed);
    else
      positive(src, k + "top_speed", r.top_speed);
    if (!(r.steer_limit >= 0 && r.steer_limit < 0.5 * std::numbers::pi))
      bad(src, k + "steer_limit", "must be in [0, pi/2)");
    positive(src, k + "accel", r.accel);
    positive(src, k + "steer_rate", r.steer_rate);
    if (r.length >= s.field.length || r.width >= s.field.width)
      bad(src, k + "length", "robot does not fit the field");
    check_region(k + "start", r.start);
  }
}

WorldSpec world_spec_from_toml(const toml::table& root, const std::string& source) {
  WorldSpec s = default_world_spec();
  if (const toml::node* w = root.get("world")) {
    if (!w->is_table()) throw InputError(source + ": world: must be a table");
    TomlReader rd(w->as_table(), source, "world");
    read_world(rd, s);
  }
  validate_world_spec(s, source);
  return s;
}

toml::table parse_config_file(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  const std::string source = path.string();
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ": " +
                     printable(e.description(), 200));
  }
  if (root.empty()) {
    throw InputError(source +
                     ": the config is empty (no tables or keys); an empty or truncated file is "
                     "not taken for the defaults (omit --config for configs/paper.toml)");
  }
  return root;
}

WorldSpec load_world_spec(const std::filesystem::path& path) {
  return world_spec_from_toml(parse_config_file(path), path.string());
}

}  // namespace cvarl::world
