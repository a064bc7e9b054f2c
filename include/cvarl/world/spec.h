// The immutable description of a soccer world: field, goal, ball, robots,
// cameras, timing and rewards. Read from the [world] tables of a TOML config
// (configs/paper.toml documents every key); never changes during a run. The
// defaults below are configs/paper.toml's values (default_world_spec() adds
// its robots; tests/world/default_world_test.cc keeps the two equal).
#pragma once

#include <string>
#include <vector>

#include "cvarl/world/types.h"

namespace cvarl::world {

struct FieldSpec {
  double length = 4.0;  // along x, m
  double width = 3.0;   // along y, m
  // > 0: each corner is cut by a wall at 45 degrees with legs this long
  // along the two walls (world/corner_fillets.h); 0: square corners.
  double corner_fillet = 0.5;  // m, in [0, min(length/2, (width - goal.width)/2)]
  friend bool operator==(const FieldSpec&, const FieldSpec&) = default;
};

struct GoalSpec {
  double width = 1.2;                               // mouth width along y, m, centred on y = 0
  double height = 0.5;                              // crossbar height, m
  double depth = 0.3;                               // how deep the net box is behind the wall, m
  std::array<double, 3> colour = {1.0, 0.85, 0.0};  // RGB in [0,1], yellow
  friend bool operator==(const GoalSpec&, const GoalSpec&) = default;
};

// The slowest forward speed (m/s) at which MuJoCo's kicker fires.
inline constexpr double kKickMinSpeed = 0.05;

struct BallSpec {
  double radius = 0.11;        // m
  double deceleration = 0.35;  // rolling deceleration, m/s^2
  double restitution = 0.6;    // wall bounce, normal speed ratio
  double kick_speed = 1.4;     // speed given by a robot's front bumper moving into it, m/s
  std::array<double, 3> colour = {1.0, 0.45, 0.0};  // orange
  friend bool operator==(const BallSpec&, const BallSpec&) = default;
};

struct Region {  // axis-aligned start region, m
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  double theta_min = 0, theta_max = 0;  // heading range, rad
  friend bool operator==(const Region&, const Region&) = default;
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
  friend bool operator==(const RobotSpec&, const RobotSpec&) = default;
};

struct CameraSpec {
  double hfov = 1.2;  // horizontal field of view, rad
  int width = 160;    // image size, px
  int height = 120;
  double mount_height = 0.35;  // m above the floor
  double tilt = 0.35;          // downward tilt, rad
  double forward = 0.15;       // mount ahead of the body centre, m
  double noise_std = 0.01;     // Gaussian noise on normalised features
  double min_pixels = 2.0;     // smaller projections count as out of view
  friend bool operator==(const CameraSpec&, const CameraSpec&) = default;
};

struct RewardSpec {
  double goal = 1.0;
  double pass = 1.0;
  double collision = -0.3;
  friend bool operator==(const RewardSpec&, const RewardSpec&) = default;
};

struct RefereeSpec {
  // A ball last touched by a passer "reaches" a shooter (a pass) when it
  // touches the shooter or its centre comes within radius + pass_reach of
  // the shooter's body box, m.
  double pass_reach = 0.10;
  friend bool operator==(const RefereeSpec&, const RefereeSpec&) = default;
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
  int step_limit = 500;         // steps per trial before truncation
  Region ball_start = {0.75, 0.95, 0.45, 0.65, 0, 0};

  friend bool operator==(const WorldSpec&, const WorldSpec&) = default;

  int robot_index(Role role) const {
    for (size_t i = 0; i < robots.size(); ++i)
      if (robots[i].role == role) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace cvarl::world
