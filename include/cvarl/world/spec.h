// The immutable description of a soccer world: field, goal, ball, robots,
// cameras, timing and rewards. Read from the [world] tables of a TOML config
// (configs/paper.toml documents every key); never changes during a run.
#pragma once

#include <string>
#include <vector>

#include "cvarl/world/types.h"

namespace cvarl::world {

struct FieldSpec {
  double length = 4.0;  // along x, m
  double width = 3.0;   // along y, m
  // A robot driving into a wall within this angle of the wall's normal
  // stops there (its wheels do not slip sideways, as MuJoCo's robots show);
  // at shallower angles, and always with 0, its body slides along the wall.
  double wall_stall_angle = 0.0;  // rad, in [0, pi/2)
  // > 0: each corner is cut by a wall at 45 degrees with legs this long
  // along the two walls (world/corner_fillets.h); 0: square corners.
  double corner_fillet = 0.0;  // m, in [0, min(length/2, (width - goal.width)/2)]
  // 1: each fillet is that one 45-degree wall; more: that many chords of the
  // quarter circle of radius corner_fillet tangent to both walls (since
  // session 25), whose joints are flatter than the one wall's 135 degrees.
  int corner_segments = 1;  // in [1, 16]
};

struct GoalSpec {
  double width = 1.2;                               // mouth width along y, m, centred on y = 0
  double height = 0.5;                              // crossbar height, m
  double depth = 0.3;                               // how deep the net box is behind the wall, m
  std::array<double, 3> colour = {1.0, 0.85, 0.0};  // RGB in [0,1], yellow
};

// The slowest forward speed (m/s) at which MuJoCo's kicker fires, and the
// simulation's with [world.ball] solid.
inline constexpr double kKickMinSpeed = 0.05;

struct BallSpec {
  double radius = 0.11;        // m
  double deceleration = 0.35;  // rolling deceleration, m/s^2
  double restitution = 0.6;    // wall bounce, normal speed ratio
  double kick_speed = 1.4;     // speed given by a robot's front bumper moving into it, m/s
  // As MuJoCo's ball is (beyond the paper; false is the paper's bumper): a
  // robot cannot push it through a wall or another robot but stalls against
  // it, and the front bumper kicks once per touch, only above
  // kKickMinSpeed, re-armed after a control period off the ball.
  bool solid = false;
  std::array<double, 3> colour = {1.0, 0.45, 0.0};  // orange
};

struct Region {  // axis-aligned start region, m
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  double theta_min = 0, theta_max = 0;  // heading range, rad
};

struct RobotSpec {
  std::string name;  // "passer", "shooter", ...
  Role role = Role::Shooter;
  double length = 0.45;       // body, m
  double width = 0.35;        // body, m
  double height = 0.30;       // body box height seen by the cameras, m
  double wheelbase = 0.30;    // front-rear axle distance, m
  double top_speed = 0.5;     // |v| = 1 maps to this, m/s
  double steer_limit = 0.45;  // |phi| = 1 maps to this front angle, rad
  double accel = 1.5;         // speed change limit, m/s^2
  double steer_rate = 3.0;    // steering change limit, rad/s
  Region start;
  std::array<double, 3> colour = {0.1, 0.3, 0.9};        // body
  std::array<double, 3> marker_front = {0.0, 0.8, 0.2};  // two-colour marker: front
  std::array<double, 3> marker_back = {0.9, 0.1, 0.8};   // two-colour marker: back
};

struct CameraSpec {
  double hfov = 1.2;  // horizontal field of view, rad
  int width = 160;    // image size, px
  int height = 120;
  double mount_height = 0.35;  // m above the floor
  double tilt = 0.35;          // downward tilt, rad
  double forward = 0.15;       // mount ahead of the body centre, m
  double noise_std = 0.0;      // Gaussian noise on normalised features
  double dropout = 0.0;        // probability a visible target is reported out of view
  double min_pixels = 2.0;     // smaller projections count as out of view
};

struct RewardSpec {
  double goal = 1.0;
  double pass = 1.0;
  double collision = -0.3;
  // Beyond the paper (0: none): to a robot, for every control step its body
  // is pressed against a wall, in its task reward (docs/world.md, "Referee").
  double wall = 0.0;
};

struct RefereeSpec {
  // A ball last touched by a passer "reaches" a shooter (a pass) when it
  // touches the shooter or its centre comes within radius + pass_reach of
  // the shooter's body box, m.
  double pass_reach = 0.10;
  // A ball touching the goal-line wall outside the mouth ends the trial as
  // "ball out". When false the wall just bounces it and play goes on (the
  // paper's field has walls all round; its trials run ~500 steps).
  bool goal_line_out = true;
};

// [world.variation]: the simulation's physics varied from trial to trial
// (domain randomisation), for the experiment's learning trials only
// (KinematicPhysics::set_varied). Each trial draws, from its own seed,
// every ball value as nominal x U(1 - d, 1 + d) with d the key's value,
// each robot's wheel-speed gain as U(1 - motor_gain, 1 + motor_gain), its
// front steering offset as U(-steer_offset, steer_offset) rad, and an
// actuation latency of 0 .. latency_steps control periods. All 0: off.
struct VariationSpec {
  double deceleration = 0.0;  // relative half-widths, in [0, 1)
  double kick_speed = 0.0;
  double restitution = 0.0;  // the drawn value is clamped to [0, 1]
  double motor_gain = 0.0;
  double steer_offset = 0.0;  // rad, in [0, 0.5]
  int latency_steps = 0;      // in [0, 5]
  bool validation = false;    // the restarts' validation trials vary too
  // false (with validation): the learning trials keep the spec's physics,
  // and only the validations that choose among the restarts' learners vary.
  bool learning = true;

  bool any() const {
    return deceleration > 0 || kick_speed > 0 || restitution > 0 || motor_gain > 0 ||
           steer_offset > 0 || latency_steps > 0;
  }
};

struct WorldSpec {
  FieldSpec field;
  GoalSpec goal;
  BallSpec ball;
  std::vector<RobotSpec> robots;  // index order is the robot index everywhere
  CameraSpec camera;
  RewardSpec rewards;
  RefereeSpec referee;
  double control_period = 0.1;  // s per step
  int substeps = 4;             // integration substeps per control period
  int step_limit = 600;         // steps per trial before truncation
  // The simulation's robots act on each command this many control periods
  // late (stop before the first), in [0, 5]; [world.variation] latency_steps
  // adds 0..its value per trial. The real world's is [real] latency_steps.
  int latency_steps = 0;
  Region ball_start;
  VariationSpec variation;

  int robot_index(Role role) const {
    for (size_t i = 0; i < robots.size(); ++i)
      if (robots[i].role == role) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace cvarl::world
