#include "cvarl/experiment/replay.h"

#include <nlohmann/json.hpp>

#include "cvarl/core/atomic_file.h"

namespace cvarl::experiment {

void write_replay(const std::filesystem::path& path, const world::WorldSpec& spec,
                  const std::string& world_name, const TrialRecord& trial) {
  nlohmann::json j;
  j["world"] = world_name;
  j["field"] = {{"length", spec.field.length}, {"width", spec.field.width}};
  if (spec.field.corner_fillet > 0) j["field"]["corner_fillet"] = spec.field.corner_fillet;
  j["goal"] = {{"width", spec.goal.width}};
  j["ball_radius"] = spec.ball.radius;
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& r : spec.robots) {
    robots.push_back({{"name", r.name},
                      {"role", world::role_name(r.role)},
                      {"length", r.length},
                      {"width", r.width}});
  }
  j["robots"] = robots;
  nlohmann::json steps = nlohmann::json::array();
  // Events are those of the step that led into each recorded state.
  for (size_t t = 0; t < trial.size(); ++t) {
    const world::WorldState& ws = trial[t].state;
    nlohmann::json poses = nlohmann::json::array();
    for (const auto& r : ws.robots) poses.push_back({r.pose.x, r.pose.y, r.pose.theta});
    nlohmann::json events = nlohmann::json::array();
    if (ws.contacts.robot_robot) events.push_back("collision");
    steps.push_back(
        {{"t", t}, {"robots", poses}, {"ball", {ws.ball.x, ws.ball.y}}, {"events", events}});
  }
  j["steps"] = steps;
  write_file_atomic(path, j.dump() + "\n");
}

}  // namespace cvarl::experiment
