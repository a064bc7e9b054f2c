// Replay files of sample trials (docs/formats.md, read by the report):
// {"world", "field", "goal", "ball_radius", "robots": [{name, role, length,
// width}], "steps": [{"t", "robots": [[x, y, theta]...], "ball": [x, y],
// "events": [...]}]}.
#pragma once

#include <filesystem>
#include <string>

#include "cvarl/experiment/rollout.h"
#include "cvarl/world/spec.h"

namespace cvarl::experiment {

void write_replay(const std::filesystem::path& path, const world::WorldSpec& spec,
                  const std::string& world_name, const TrialRecord& trial);

}  // namespace cvarl::experiment
