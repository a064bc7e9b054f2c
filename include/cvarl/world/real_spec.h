// The "real" environment's extra knobs: what makes the MuJoCo world with
// rendered cameras differ from the fast simulation beyond what contact
// physics and pixels bring by themselves (the reality gap, docs/real.md).
// Read from the TOML table [real] (world/real_spec_toml.cc); immutable
// during a run, like WorldSpec.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "cvarl/world/spec.h"

namespace cvarl::world {

// Which headless OpenGL implementation renders the cameras.
enum class GlBackend { Auto, Egl, OsMesa };

// One real robot's camera as it is mounted: the nominal [world.camera]
// values with that robot's [real] camera_* entries applied (docs/real.md).
struct MountedCamera {
  double hfov = 1.2;           // horizontal field of view, rad
  double tilt = 0.35;          // pitched down, rad
  double mount_height = 0.35;  // optical centre above the floor, m
  double forward = 0.15;       // ahead of the body centre, m
  double roll = 0.0;           // about the optical axis, rad; + = right side up
  double lens_offset = 0.0;    // principal point right of the image centre, fraction of the width
};

struct RealSpec {
  // --- actuation (per robot, indexed like WorldSpec::robots; a missing
  // entry means the neutral value) ---
  // Multiplies the commanded wheel speed: the robots' motors differ.
  std::vector<double> motor_gain = {0.92, 1.06};
  // Added to the commanded front steering angle (rear gets its negative), rad.
  std::vector<double> steer_offset = {0.03, -0.02};
  // Whole control periods between a command and its effect (0 = none).
  int latency_steps = 1;
  // Relative Gaussian jitter of the wheel speed, redrawn every control
  // period from the episode's seed (0 = none).
  double motor_noise = 0.05;
  // The stall reflex (beyond the paper; the robots' firmware, below the
  // learned policy): a robot commanded to drive that has moved slower than
  // kStallSpeed for `stall_steps` control periods in a row drives the other
  // way, steering the other way, at half its top speed for `backoff_steps`
  // periods; then its commands act again. 0 = no reflex (MuJoCo's robots
  // stay pressed against a wall; docs/real.md).
  int stall_steps = 10;
  int backoff_steps = 15;
  // true: the reflex turns while it backs off: full steering lock, to the
  // side that turns the robot's heading towards the field's centre, so that
  // it does not drive straight back into the wall; false: the mirrored
  // steering (a robot that drove head-on backs off straight).
  bool backoff_turn = true;

  // --- cameras (per robot like the actuation; a missing entry means the
  // [world.camera] value, or 0 for roll and lens offset): manufacturing
  // and mounting tolerances of each robot's camera ---
  // Pitched down, rad; the optical centre above the floor, m; the
  // horizontal field of view, rad (all three absolute); the roll about the
  // optical axis, rad, + = right side up; the principal point's shift,
  // fraction of the width, + = right.
  std::vector<double> camera_tilt = {0.34, 0.40};
  std::vector<double> camera_height = {0.345, 0.365};
  std::vector<double> camera_hfov = {1.21, 1.15};
  std::vector<double> camera_roll = {-0.01, 0.02};
  std::vector<double> camera_lens_offset = {-0.005, 0.015};

  // --- ball ---
  // Rolling deceleration of the ball on the carpet, m/s^2; negative means
  // "the simulation's ball.deceleration". Realised as MuJoCo rolling friction.
  double ball_deceleration = 0.5;
  // Mass of the ball, kg.
  double ball_mass = 0.25;
  // The front bumper's kicker: when a robot driving forward first touches
  // the ball with its front face, the ball's speed along the robot's heading
  // becomes at least the robot's speed plus this, m/s (0 = pushing only).
  // Negative means "the simulation's ball.kick_speed".
  double kick_speed = 1.2;
  // The ball's bounce off walls and robots (the normal velocity's
  // restitution; MujocoPhysics::bounce applies it on MuJoCo's soft
  // contacts). Negative: the simulation's ball.restitution.
  double restitution = -1.0;

  // --- the field ---
  // Height of the field's walls, m (the goal's side walls included). At the
  // default 0.15, under the ball's diameter, MuJoCo's ball sometimes leaves
  // the field over a wall (results.json "ball_escaped"; docs/real.md).
  double wall_height = 0.15;
  // Sliding friction of the walls', the nets' and the robot bodies' contacts
  // (they take precedence over the ball's own); fixed, not a config key.
  static constexpr double wall_friction = 0.1;

  // --- MuJoCo integration ---
  double timestep = 0.005;  // s; the control period is rounded to a whole number of these

  // --- lighting (multipliers of the nominal scene lights, 1 = nominal) ---
  double headlight = 0.8;  // the camera-attached light's diffuse intensity
  double ambient = 1.1;    // the ambient term of every light
  double top_light = 0.9;  // the overhead directional light's diffuse intensity

  // --- vision ---
  double pixel_noise = 4.0;  // Gaussian noise on rendered RGB values, in 0..255 units
  int render_width = 160;    // px; the camera's hfov is kept, fovy follows the aspect
  int render_height = 120;
  GlBackend gl = GlBackend::Auto;  // the CVARL_GL environment variable overrides it
  // --- ablating the gap (docs/real.md, "The reality gap") ---
  // "kinematic": the simulation's physics instead of MuJoCo (then the
  // dynamics keys above have no effect); "analytic": the simulation's pinhole
  // camera instead of rendering and segmentation (then the camera_* mounts,
  // lighting and pixel keys have no effect). The defaults are the real world.
  std::string physics_kind = "mujoco";
  std::string camera_kind = "rendered";

  friend bool operator==(const RealSpec&, const RealSpec&) = default;

  double gain(int robot) const {
    return robot >= 0 && robot < static_cast<int>(motor_gain.size()) ? motor_gain[robot] : 1.0;
  }
  double offset(int robot) const {
    return robot >= 0 && robot < static_cast<int>(steer_offset.size()) ? steer_offset[robot] : 0.0;
  }
  // Robot `robot`'s camera: `nominal` ([world.camera]) with its camera_* entries.
  MountedCamera camera(const CameraSpec& nominal, int robot) const;
  // The real ball: `nominal` ([world.ball]) with ball_deceleration,
  // kick_speed and restitution where they are set (not negative).
  BallSpec ball(const BallSpec& nominal) const;
};

// Reads the table [real] of a parsed config. Absent table: every default.
// Strict: an unknown key or a bad value throws cvarl::InputError naming
// `source` and the dotted key (e.g. "cfg.toml: real.latency_steps: ...").
// Other top-level tables are ignored.
RealSpec real_spec_from_toml(const toml::table& root, const std::string& source);

// Checks `real` against the world it is used with: the per-robot arrays may
// not be longer than world.robots. Throws InputError naming `source` and
// the key.
void check_real_spec(const RealSpec& real, const WorldSpec& world, const std::string& source);

// "auto", "egl", "osmesa" <-> GlBackend; parse throws InputError naming `what`.
GlBackend parse_gl_backend(const std::string& name, const std::string& what);
const char* gl_backend_name(GlBackend backend);

}  // namespace cvarl::world
