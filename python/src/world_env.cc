#include "world_env.h"

#include <cstring>

#include "cvarl/core/error.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/experiment/config.h"
#include "cvarl/experiment/sim_env.h"
#include "cvarl/experiment/transfer.h"
#include "cvarl/vision/rendered_camera.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::python {

int event_bits(const world::Events& e) {
  return (e.goal ? kGoal : 0) | (e.pass ? kPass : 0) | (e.clean_pass ? kCleanPass : 0) |
         (e.collision ? kCollision : 0) | (e.ball_out ? kBallOut : 0);
}

int observation_size(int robots) {
  // ball 4 + 1, goal 11 + 1, every other robot 5 + 1.
  return 5 + 12 + 6 * (robots > 1 ? robots - 1 : 0);
}

void write_observations(const std::vector<world::Observation>& obs, double* out) {
  for (const world::Observation& o : obs) {
    for (const world::Features& f : o.targets) {
      const int k = f.size();
      std::memcpy(out, f.v.data(), sizeof(double) * static_cast<std::size_t>(k));
      out[k] = f.visible ? 1.0 : 0.0;
      out += k + 1;
    }
  }
}

world::Action action_of(long index, int robot) {
  if (index < 0 || index >= world::kNumActions) {
    throw InputError("action of robot " + std::to_string(robot) + ": " + std::to_string(index) +
                     " is not an action index 0..6");
  }
  return world::kActions[static_cast<std::size_t>(index)];
}

WorldEnv::WorldEnv(const std::string& config, const std::string& world, std::uint64_t seed,
                   bool hashing, bool experiment_camera, bool scripted_keepers)
    : world_(world), hashing_(hashing) {
  if (world == "sim" && experiment_camera) {
    env_ = experiment::make_sim_env(world::load_world_spec(config));
  } else if (world == "sim") {
    env_ = std::make_unique<env::Env>(env::make_simulation_env(world::load_world_spec(config)));
  } else if (world == "real") {
    const experiment::ExperimentConfig cfg = experiment::load_experiment_config(config);
    if (cfg.real.camera_kind == "analytic") {
      env_ = experiment::make_real_env(cfg, seed);
    } else {
      // experiment::make_real_env's world, keeping the rendered camera's frames.
      std::unique_ptr<world::Physics> physics = experiment::make_real_physics(cfg);
      auto camera = std::make_unique<vision::RenderedCamera>(cfg.world, cfg.real, seed);
      rendered_ = camera.get();
      env_ = std::make_unique<env::Env>(cfg.world, std::move(physics), std::move(camera));
    }
  } else {
    throw InputError("world: \"" + world + "\" is not a world (known: sim, real)");
  }
  played_.resize(static_cast<std::size_t>(robots()));
  for (const world::RobotSpec& r : env_->spec().robots) {
    if (scripted_keepers && r.role == world::Role::Goalkeeper) keeper_.emplace(env_->spec());
  }
}

const world::Action& WorldEnv::played(int robot) const {
  if (robot < 0 || robot >= robots()) throw InputError("robot index out of range");
  return played_[static_cast<std::size_t>(robot)];
}

const cv::Mat* WorldEnv::camera_image(int robot) const {
  if (rendered_ == nullptr || robot < 0 || robot >= robots()) return nullptr;
  const cv::Mat& m = rendered_->image_of(robot);
  return m.empty() ? nullptr : &m;
}

void WorldEnv::reset(std::uint64_t seed) {
  last_ = &env_->reset(seed);
  hash_ = world::TrajectoryHash();
  if (hashing_) hash_.add(env_->state());
}

const env::StepResult& WorldEnv::step(const std::vector<world::Action>& actions) {
  if (last_ == nullptr) throw InputError("step: call reset first");
  if (last_->terminated || last_->truncated) {
    throw InputError("step: the episode has ended; call reset");
  }
  played_ = actions;
  if (keeper_) keeper_->act_goalkeepers(env_->state(), played_);
  last_ = &env_->step(played_);
  if (hashing_) hash_.add(env_->state());
  return *last_;
}

}  // namespace cvarl::python
