#include "cvarl/env/feature_columns.h"

namespace cvarl::env {

namespace {
constexpr const char* kBall[] = {"cx", "cy", "w", "h"};
constexpr const char* kGoal[] = {"c1x", "c1y", "c2x", "c2y", "c3x", "c3y",
                                 "c4x", "c4y", "cx",  "cy",  "area"};
constexpr const char* kRobot[] = {"cx", "cy", "w", "h", "heading"};
static_assert(std::size(kBall) == world::feature_size(world::TargetKind::Ball));
static_assert(std::size(kGoal) == world::feature_size(world::TargetKind::Goal));
static_assert(std::size(kRobot) == world::feature_size(world::TargetKind::Robot));
}  // namespace

std::span<const char* const> feature_names(world::TargetKind kind) {
  switch (kind) {
    case world::TargetKind::Ball:
      return kBall;
    case world::TargetKind::Goal:
      return kGoal;
    case world::TargetKind::Robot:
      return kRobot;
  }
  return {};
}

std::string target_name(const world::WorldSpec& spec, const world::Features& f) {
  switch (f.kind) {
    case world::TargetKind::Ball:
      return "ball";
    case world::TargetKind::Goal:
      return "goal";
    case world::TargetKind::Robot:
      return spec.robots.at(f.robot).name;
  }
  return {};
}

std::vector<std::string> target_names(const world::WorldSpec& spec, int observer) {
  std::vector<std::string> out = {"ball", "goal"};
  for (size_t j = 0; j < spec.robots.size(); ++j)
    if (static_cast<int>(j) != observer) out.push_back(spec.robots[j].name);
  return out;
}

std::vector<std::string> csv_columns(const world::WorldSpec& spec) {
  std::vector<std::string> cols = {"episode", "t"};
  for (const auto& r : spec.robots) {
    cols.push_back(r.name + ".u_v");
    cols.push_back(r.name + ".u_phi");
  }
  for (size_t i = 0; i < spec.robots.size(); ++i) {
    const std::string& obs = spec.robots[i].name;
    for (const std::string& target : target_names(spec, static_cast<int>(i))) {
      const world::TargetKind kind = target == "ball"   ? world::TargetKind::Ball
                                     : target == "goal" ? world::TargetKind::Goal
                                                        : world::TargetKind::Robot;
      for (const char* f : feature_names(kind)) cols.push_back(obs + "." + target + "." + f);
      cols.push_back(obs + "." + target + ".visible");
    }
  }
  return cols;
}

}  // namespace cvarl::env
