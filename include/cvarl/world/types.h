// Plain data shared by every world: actions, poses, the mutable world state,
// per-target image features and events. MuJoCo-style split: the immutable
// WorldSpec (spec.h) never changes during a run; WorldState does.
//
// Units: SI and radians. Field frame: origin at the field centre, x towards
// the goal (the goal mouth is on the wall x = +length/2), y to the left,
// theta counter-clockwise from +x.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace cvarl::world {

// u = [v, phi], v (motor) and phi (steering) in {-1, 0, 1} (paper Sec. 5.1).
struct Action {
  int v = 0;
  int phi = 0;
  friend bool operator==(const Action&, const Action&) = default;
};

// The paper's 7 actions: stop, and forward/backward each with
// left/straight/right steering. Index order is part of the Q-table format.
inline constexpr int kNumActions = 7;
inline constexpr std::array<Action, kNumActions> kActions = {{
    {0, 0},    // 0 stop
    {1, 0},    // 1 forward
    {1, 1},    // 2 forward left
    {1, -1},   // 3 forward right
    {-1, 0},   // 4 backward
    {-1, 1},   // 5 backward left
    {-1, -1},  // 6 backward right
}};

// What a robot is for: the referee credits passes to passers, goals to
// shooters and charges them to goalkeepers (env/referee.h).
enum class Role { Passer, Shooter, Goalkeeper };

// "passer", "shooter", "goalkeeper": the config's and the files' spelling.
constexpr const char* role_name(Role r) {
  return r == Role::Passer ? "passer" : r == Role::Shooter ? "shooter" : "goalkeeper";
}

// An angle brought into (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

struct Pose {
  double x = 0, y = 0, theta = 0;
};

struct RobotState {
  Pose pose;
  double speed = 0;  // signed forward speed, m/s
  double steer = 0;  // front steering angle, rad (rear is -steer)
};

struct BallState {
  double x = 0, y = 0, vx = 0, vy = 0;
};

// What the physics reports of one control step besides the poses.
struct Contacts {
  bool robot_robot = false;  // any two robots touched during the step
  int ball_touched_by = -1;  // index of the robot that last touched the ball in the step, or -1
  // The ball touched the goal-line wall (x = +length/2) outside the goal
  // mouth during the step, even if it bounced back before the end of it.
  bool ball_hit_goal_line = false;
  // The ball's centre crossed into the goal mouth during the step
  // (x >= length/2 - radius with |y| < goal.width/2). The referee also checks
  // the end-of-step state, so a world may leave this false.
  bool ball_in_goal = false;
  // The ball touched a wall, a corner fillet or the goal's net box during
  // the step (the goal-line wall outside the mouth included).
  bool ball_hit_wall = false;
  // The ball touched one of them after the step's last robot touch (in the
  // substep of that touch or later), or at any time in the step when no
  // robot touched the ball: the referee's clean pass (referee.h).
  bool ball_wall_after_touch = false;
  // Bit i: robot i's body pressed against a wall (or the goal's net) during
  // the step: the kinematic physics clamped or stalled it there, MuJoCo
  // reported a contact. Robots beyond 32 are not reported.
  std::uint32_t robots_at_wall = 0;
};

// Robot i's bit in a per-robot mask such as Contacts::robots_at_wall (0 for
// robots beyond 32, which the masks do not report).
constexpr std::uint32_t robot_bit(int i) { return i >= 0 && i < 32 ? 1u << i : 0u; }

struct WorldState {
  std::vector<RobotState> robots;
  BallState ball;
  Contacts contacts;
  std::int64_t step = 0;  // control steps since reset
};

// Image features of one target as one robot's camera sees it.
// Sizes (DESIGN): ball 4 = centroid x, y, box width, height;
// goal 11 = 4 mouth corners (x, y each), centroid x, y, area;
// robot 5 = centroid x, y, box width, height, heading cue.
// Normalised image coordinates: x in [-1, 1] left to right, y in [-1, 1]
// top to bottom, sizes as fractions of the image width/height, area as a
// fraction of the image area. Out of view (docs/world.md): visible = false
// and every entry 0.
enum class TargetKind { Ball, Goal, Robot };

inline constexpr int feature_size(TargetKind k) {
  return k == TargetKind::Ball ? 4 : (k == TargetKind::Goal ? 11 : 5);
}

struct Features {
  TargetKind kind = TargetKind::Ball;
  int robot = -1;  // for kind == Robot: the observed robot's index
  bool visible = false;
  std::array<double, 11> v{};
  int size() const { return feature_size(kind); }
};

// One robot's view: targets in the fixed order ball, goal, then every other
// robot in ascending index.
struct Observation {
  std::vector<Features> targets;
};

// How many targets each of `robots` robots sees: the ball, the goal and the
// other robots.
constexpr int num_targets(int robots) { return 2 + (robots > 1 ? robots - 1 : 0); }

// Gives `o` the num_targets(robots) targets of robot `robot`'s view in the
// order above, each with its kind and (robots only) robot index; their
// features are left as they were. Every camera and Env's blank view use it.
inline void lay_out_observation(int robot, int robots, Observation& o) {
  o.targets.resize(static_cast<std::size_t>(num_targets(robots)));
  o.targets[0].kind = TargetKind::Ball;
  o.targets[0].robot = -1;
  o.targets[1].kind = TargetKind::Goal;
  o.targets[1].robot = -1;
  std::size_t k = 2;
  for (int j = 0; j < robots; ++j) {
    if (j == robot) continue;
    o.targets[k].kind = TargetKind::Robot;
    o.targets[k].robot = j;
    ++k;
  }
}

struct Events {
  bool goal = false;        // ball entered the goal mouth
  bool pass = false;        // a ball last kicked by a passer reached a shooter
  bool clean_pass = false;  // that pass reached the shooter from in front, off no wall (referee.h)
  bool collision = false;   // two robots touched
  bool ball_out = false;    // ball left the field (not through the goal)
};

}  // namespace cvarl::world
