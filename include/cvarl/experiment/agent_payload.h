// Agents as a checkpoint payload: {"<robot index>": agent JSON}.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cvarl/experiment/protocol.h"
#include "cvarl/world/spec.h"

namespace cvarl::experiment {

// The agents of `robots` as a payload, and back into a team (each robot
// acting in its role in `spec`). restore_agents throws an InputError naming
// `where` and the robot's key.
nlohmann::json agents_to_json(const Team& team, const std::vector<size_t>& robots);
void restore_agents(const nlohmann::json& j, const world::WorldSpec& spec, Team& team,
                    const std::string& where);

}  // namespace cvarl::experiment
