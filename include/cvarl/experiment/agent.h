// A robot's decision maker over its state vector, as the protocol sees it:
// act (greedy, or exploring with probability `explore`), learn from one
// transition, and serialise. ModularAgent (the paper's method) and
// TabularAgent (the baselines) adapt learn/'s pieces to this interface.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "cvarl/experiment/config.h"
#include "cvarl/experiment/state_source.h"

namespace cvarl::experiment {

// The reward of one step split by its origin, so that each module learns
// from its own part (task: goal or pass; collision: robot-robot contact).
struct StepReward {
  double task = 0;
  double collision = 0;
  double total() const { return task + collision; }
};

class Agent {
 public:
  virtual ~Agent() = default;
  virtual int act(const Eigen::VectorXd& s, std::mt19937_64& rng, double explore) = 0;
  // One (semi-Markov) transition: the action a was held for `steps` steps
  // from s to s_next, `r` is the discounted reward collected over them.
  virtual void learn(const Eigen::VectorXd& s, int a, const StepReward& r,
                     const Eigen::VectorXd& s_next, bool terminal, int steps) = 0;
  // The discrete state the agent sees in s (its table row or combined cell);
  // the protocol holds an action until it changes.
  virtual std::uint64_t key(const Eigen::VectorXd& s) const = 0;
  // Called after the last learn() of a trial (eligibility traces end there).
  virtual void end_trial() {}
  // Called between the module-learning and the coordination stages.
  virtual void coordinate() {}
  // A coordinated modular agent's modules go on learning from their own
  // rewards besides the re-learning area (the passer's second turn), at no
  // more than the schedule's floor learning rate. Other agents ignore it.
  virtual void keep_modules_learning() {}
  virtual nlohmann::json to_json() const = 0;
  // An independent copy in the same state (what load_agent(to_json()) gives,
  // without the JSON round trip: each of a turn's restarts starts from one).
  virtual std::unique_ptr<Agent> clone() const = 0;
  virtual std::string describe() const = 0;
  // The same kind of agent over a new state layout (the real environment's
  // re-identified models), quantisers fitted on `new_states`, action values
  // carried over through paired samples: row t of `old_states` (this agent's
  // layout) and of `new_states` are the same time step (learn/value_transfer.h).
  virtual std::unique_ptr<Agent> transfer(const std::vector<Segment>& new_segments,
                                          const Eigen::MatrixXd& old_states,
                                          const Eigen::MatrixXd& new_states,
                                          const LearnConfig& cfg) const = 0;
};

// The paper's agent: a task module over the task's targets and a collision
// module over the other robot(s); quantisers fitted on `samples`.
std::unique_ptr<Agent> make_modular_agent(const std::vector<Segment>& segments, world::Role role,
                                          const Eigen::MatrixXd& samples, const LearnConfig& cfg);

// One Q table over the whole quantised state, learning the summed reward.
std::unique_ptr<Agent> make_tabular_agent(const std::vector<Segment>& segments,
                                          const Eigen::MatrixXd& samples, const LearnConfig& cfg);

// The agent a to_json() document describes (a checkpoint's): quantisers,
// Q tables, visit counts and stage exactly as saved; a modular agent acts as
// `role`. InputError naming the key when the document is not one.
std::unique_ptr<Agent> load_agent(const nlohmann::json& j, world::Role role);

}  // namespace cvarl::experiment
