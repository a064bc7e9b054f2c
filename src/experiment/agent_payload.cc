// Agents as a checkpoint payload: {"<robot index>": agent JSON} of the
// robots that learn in a step, and back into a team.
#include "cvarl/experiment/agent_payload.h"

#include <fmt/format.h>

#include "cvarl/core/printable.h"
#include "cvarl/experiment/agent.h"
#include "experiment/checkpoint_errors.h"

namespace cvarl::experiment {

using internal::damaged;
using nlohmann::json;

json agents_to_json(const Team& team, const std::vector<size_t>& robots) {
  json out = json::object();
  for (size_t r : robots) {
    if (team.agents[r]) out[std::to_string(r)] = team.agents[r]->to_json();
  }
  return out;
}

void restore_agents(const json& j, const world::WorldSpec& spec, Team& team,
                    const std::string& where) {
  if (!j.is_object()) damaged(where, "key 'agents': expected an object");
  for (const auto& [key, agent] : j.items()) {
    size_t r = spec.robots.size();
    try {
      size_t used = 0;
      r = std::stoul(key, &used);
      if (used != key.size()) r = spec.robots.size();
    } catch (const std::exception&) {
    }
    if (r >= spec.robots.size() || r >= team.agents.size()) {
      damaged(where, "key 'agents." + printable(key) + "': not a robot index");
    }
    try {
      team.agents[r] = load_agent(agent, spec.robots[r].role);
    } catch (const InputError& e) {
      damaged(where, fmt::format("key 'agents.{}': {}", printable(key), e.what()));
    } catch (const json::exception& e) {
      damaged(where, fmt::format("key 'agents.{}': {}", printable(key), printable(e.what(), 200)));
    }
  }
}

}  // namespace cvarl::experiment
