#include "cvarl/env/env.h"

#include <algorithm>
#include <stdexcept>

#include "cvarl/core/random.h"
#include "cvarl/env/start_sampler.h"

namespace cvarl::env {

Env::Env(world::WorldSpec spec, std::unique_ptr<world::Physics> physics,
         std::unique_ptr<vision::Camera> camera)
    : spec_holder_(std::make_unique<world::WorldSpec>(std::move(spec))),
      spec_(*spec_holder_),
      physics_(std::move(physics)),
      camera_(std::move(camera)),
      referee_(spec_) {
  const size_t n = spec_.robots.size();
  result_.obs.resize(n);
  result_.rewards.assign(n, RobotReward{});
  for (size_t i = 0; i < n; ++i)
    world::lay_out_observation(static_cast<int>(i), static_cast<int>(n), result_.obs[i]);
}

void Env::set_blind(std::span<const char> blind) {
  if (!blind.empty() && blind.size() != spec_.robots.size())
    throw std::invalid_argument("Env::set_blind: one flag per robot expected");
  const bool any = std::any_of(blind.begin(), blind.end(), [](char b) { return b != 0; });
  if (any)
    blind_.assign(blind.begin(), blind.end());
  else
    blind_.clear();
}

namespace {

// Every target out of view, in world::Observation order.
void blank_observation(int robot, int robots, world::Observation& o) {
  world::lay_out_observation(robot, robots, o);
  for (auto& f : o.targets) {
    f.visible = false;
    f.v.fill(0.0);
  }
}

}  // namespace

void Env::observe_all() {
  if (blind_.empty()) return camera_->observe_all(physics_->state(), result_.obs);
  const int n = num_robots();
  for (int i = 0; i < n; ++i) {
    if (blind_[static_cast<size_t>(i)])
      blank_observation(i, n, result_.obs[static_cast<size_t>(i)]);
    else
      camera_->observe(physics_->state(), i, result_.obs[static_cast<size_t>(i)]);
  }
}

const StepResult& Env::reset(std::uint64_t seed) {
  Rng rng(seed);
  const world::WorldState start = sample_start_state(spec_, rng);
  physics_->reset(start, seed);
  camera_->reset(mix_seed(seed));
  referee_.reset(physics_->state());
  std::fill(result_.rewards.begin(), result_.rewards.end(), RobotReward{});
  result_.terminated = false;
  result_.truncated = false;
  result_.events = world::Events{};
  observe_all();
  return result_;
}

const StepResult& Env::step(std::span<const world::Action> actions) {
  if (static_cast<int>(actions.size()) != num_robots())
    throw std::invalid_argument("Env::step: one action per robot expected");
  physics_->step(actions);
  observe_all();
  std::fill(result_.rewards.begin(), result_.rewards.end(), RobotReward{});
  const Judgement j = referee_.judge(physics_->state(), result_.rewards);
  result_.events = j.events;
  result_.terminated = j.terminated;
  result_.truncated = j.truncated;
  return result_;
}

}  // namespace cvarl::env
