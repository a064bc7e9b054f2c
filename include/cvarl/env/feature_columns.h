// Names of the features and of the CSV columns that `cvarl simulate`
// writes and `cvarl identify` reads (docs/world.md, "CSV columns"):
//   episode, t,
//   <robot>.u_v, <robot>.u_phi                       for every robot, then
//   <robot>.<target>.<feature>..., <robot>.<target>.visible
// for every robot and every target it observes (ball, goal, then the other
// robots by name, the order of world::Observation).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::env {

// Feature names of a target kind: ball cx,cy,w,h; goal c1x..c4y,cx,cy,area;
// robot cx,cy,w,h,heading. Size equals world::feature_size(kind).
std::span<const char* const> feature_names(world::TargetKind kind);

// "ball", "goal" or the observed robot's name.
std::string target_name(const world::WorldSpec& spec, const world::Features& f);

// The target names robot `observer` sees, in Observation order.
std::vector<std::string> target_names(const world::WorldSpec& spec, int observer);

std::vector<std::string> csv_columns(const world::WorldSpec& spec);

}  // namespace cvarl::env
