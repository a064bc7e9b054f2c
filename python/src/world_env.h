// One soccer world behind the Python API: an env::Env (the simulation of
// `cvarl simulate`, or the real MuJoCo world of the protocol) whose
// observations are written as flat rows of numbers, the layout of the CSV
// columns of one robot (env/feature_columns.h): per target, in Observation
// order, its features then its visibility (1 or 0).
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cvarl/env/env.h"
#include "cvarl/env/keeper_policy.h"
#include "cvarl/vision/rendered_camera.h"
#include "cvarl/world/trajectory_hash.h"

namespace cvarl::python {

// Events of a step as bits of one integer (the Python side names them).
enum EventBit : int {
  kGoal = 1,
  kPass = 2,
  kCleanPass = 4,
  kCollision = 8,
  kBallOut = 16,
};
int event_bits(const world::Events& e);

// Entries of one robot's observation row of a world with `robots` robots.
int observation_size(int robots);

// Writes robot observations `obs` into `out` (robots x observation_size rows).
void write_observations(const std::vector<world::Observation>& obs, double* out);

// The action index (kActions) of an integer given by Python; InputError
// naming the robot when it is not 0..6.
world::Action action_of(long index, int robot);

class WorldEnv {
 public:
  // world "sim": env::make_simulation_env of the config's [world];
  // "real": experiment::make_real_env of the whole config with `seed`
  // (the real world's robot differences and camera noise).
  // `hashing`: keep the trajectory hash (hash()); off, a step is cheaper.
  // `experiment_camera` (sim only): the protocol's camera, which reports the
  // targets no state source reads as out of view (experiment/sim_env.h).
  // `scripted_keepers`: robots whose role is goalkeeper play the scripted
  // keeper (env/keeper_policy.h) whatever action they are given, as in
  // `cvarl simulate`.
  WorldEnv(const std::string& config, const std::string& world, std::uint64_t seed,
           bool hashing = true, bool experiment_camera = false, bool scripted_keepers = true);

  void reset(std::uint64_t seed);
  // One step; actions: one per robot (a scripted keeper's replaced).
  const env::StepResult& step(const std::vector<world::Action>& actions);
  // Whether robots play the scripted keeper, and robot i's action in the
  // last step (a keeper's own).
  bool has_scripted_keepers() const { return keeper_.has_value(); }
  const world::Action& played(int robot) const;
  env::Env& env() { return *env_; }
  const env::StepResult& last() const { return *last_; }
  std::uint64_t hash() const { return hash_.value(); }
  int robots() const { return env_->num_robots(); }
  const std::string& world() const { return world_; }
  // The real world's last camera frame of `robot` (RGB, top row first), or
  // null (the simulation, or no frame yet).
  const cv::Mat* camera_image(int robot) const;

 private:
  std::string world_;
  std::unique_ptr<env::Env> env_;
  const env::StepResult* last_ = nullptr;
  world::TrajectoryHash hash_;
  vision::RenderedCamera* rendered_ = nullptr;  // owned by env_
  bool hashing_ = true;
  std::optional<env::KeeperPolicy> keeper_;  // when a robot is a scripted keeper
  std::vector<world::Action> played_;
};

}  // namespace cvarl::python
