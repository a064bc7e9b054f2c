// The multi-robot environment in the spirit of PettingZoo's parallel API:
// reset(seed) and step(joint action) return every robot's observation,
// reward, terminated, truncated and the step's events. It composes a Physics
// (kinematic or MuJoCo), a Camera (analytic or rendered) and the referee
// rules (env/referee.h), so both environments share one set of rules.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cvarl/env/referee.h"
#include "cvarl/vision/camera.h"
#include "cvarl/world/physics.h"
#include "cvarl/world/spec.h"

namespace cvarl::env {

struct StepResult {
  std::vector<world::Observation> obs;  // one per robot
  std::vector<RobotReward> rewards;     // one per robot, split by origin
  bool terminated = false;              // goal or ball out
  bool truncated = false;               // step limit reached
  world::Events events;
};

class Env {
 public:
  Env(world::WorldSpec spec, std::unique_ptr<world::Physics> physics,
      std::unique_ptr<vision::Camera> camera);
  // Draws start poses from the spec's regions with an engine seeded by `seed`
  // (env/start_sampler.h); reseeds the camera with mix_seed(seed). The
  // result holds the start observations, zero rewards and no events.
  const StepResult& reset(std::uint64_t seed);
  // One control period under `actions` (one per robot). The returned
  // reference stays valid until the next reset/step; no heap allocation.
  const StepResult& step(std::span<const world::Action> actions);
  const world::WorldState& state() const { return physics_->state(); }
  const world::WorldSpec& spec() const { return spec_; }
  int num_robots() const { return static_cast<int>(spec_.robots.size()); }
  world::Physics& physics() { return *physics_; }
  // Robots whose camera is off (one flag per robot, nonzero = off; empty =
  // none): their observations report every target out of view (visible =
  // false, entries 0) and the camera does no work for them. run_trials
  // turns it on for robots standing still, whose observations nobody reads.
  // Takes effect from the next reset or step.
  void set_blind(std::span<const char> blind);

 private:
  void observe_all();

  // spec_ is held by pointer so that Env stays movable while the referee
  // keeps a stable reference to it.
  std::unique_ptr<world::WorldSpec> spec_holder_;
  const world::WorldSpec& spec_;
  std::unique_ptr<world::Physics> physics_;
  std::unique_ptr<vision::Camera> camera_;
  StepResult result_;
  Referee referee_;
  std::vector<char> blind_;  // per robot; empty when every camera is on
};

}  // namespace cvarl::env
