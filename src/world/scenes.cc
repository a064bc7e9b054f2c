#include "cvarl/world/scenes.h"

#include <numbers>
#include <stdexcept>
#include <string>

#include "cvarl/world/goal_geometry.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::world {

namespace {

RobotSpec robot(const RobotSpec& like, const std::string& name, Role role, Region start,
                std::array<double, 3> colour) {
  RobotSpec r = like;
  r.name = name;
  r.role = role;
  r.start = start;
  r.colour = colour;
  return r;
}

}  // namespace

WorldSpec world_spec_with_robots(int robots) {
  if (robots < 1 || robots > kMaxSceneRobots) {
    throw std::invalid_argument("world_spec_with_robots: 1 to " + std::to_string(kMaxSceneRobots) +
                                " robots, not " + std::to_string(robots));
  }
  WorldSpec s = default_world_spec();
  const RobotSpec passer = s.robots[0], shooter = s.robots[1];
  if (robots == 1) {
    s.robots = {shooter};
    return s;
  }
  const double half_pi = 0.5 * std::numbers::pi;
  const double line = keeper_line_x(s);
  const std::vector<RobotSpec> extra = {
      robot(shooter, "goalkeeper", Role::Goalkeeper,
            {line - 0.02, line + 0.02, -0.1, 0.1, half_pi, half_pi}, {0.8, 0.1, 0.1}),
      robot(shooter, "shooter2", Role::Shooter, {-1.2, -0.9, 0.6, 0.9, -0.3, 0.3}, {0.9, 0.9, 0.9}),
      robot(passer, "passer2", Role::Passer, {0.9, 1.2, -1.0, -0.75, 2.4, 2.9}, {0.0, 0.6, 0.6}),
      robot(shooter, "shooter3", Role::Shooter, {-1.2, -0.9, -0.9, -0.6, -0.3, 0.3},
            {0.5, 0.3, 0.1}),
  };
  for (int k = 2; k < robots; ++k) s.robots.push_back(extra[static_cast<size_t>(k - 2)]);
  return s;
}

}  // namespace cvarl::world
