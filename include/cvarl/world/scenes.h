// Worlds of more than the paper's two robots: default_world_spec() with
// robots added in a fixed order, each in a start region of its own, for the
// environments, the benchmarks and the tests of any robot count.
#pragma once

#include "cvarl/world/spec.h"

namespace cvarl::world {

// Robots a scene of world_spec_with_robots() may have.
inline constexpr int kMaxSceneRobots = 6;

// default_world_spec() with `robots` robots (1 to kMaxSceneRobots), in this
// order: the passer, the shooter (one robot: the shooter alone), a
// goalkeeper facing along its line in front of the goal
// (env/keeper_policy.h), then "shooter2", "passer2", "shooter3". Every robot
// has a body colour of its own. Throws std::invalid_argument outside 1..6.
WorldSpec world_spec_with_robots(int robots);

}  // namespace cvarl::world
