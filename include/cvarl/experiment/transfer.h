// The real environment's half of the protocol (DESIGN phase 3): the
// simulation's robots, models and policies move to the MuJoCo world with
// rendered cameras; 100 trials with semi-uniform exploration (20 % random)
// give Table 2's "before learning" column and the data to re-identify every
// model; the action values are carried over to the new state layout
// (learn/value_transfer.h, also when an estimated order grows); the robots
// re-learn in turn, and 50 greedy trials give the "after learning" column.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "cvarl/experiment/protocol.h"
#include "cvarl/world/physics.h"

namespace cvarl::experiment {

// The phases of the real world's trials (trial_seed): Table 2's before
// column, the passer's and the shooter's re-learning, the after column.
inline constexpr int kPhaseRealBefore = 21;
inline constexpr int kPhaseRealPasser = 22;
inline constexpr int kPhaseRealShooter = 23;
inline constexpr int kPhaseRealAfter = 24;

struct RealResult {
  Identification identification;
  Evaluation before, after;
  std::vector<Curve> curves;
  nlohmann::json swap;  // one-step errors of own vs swapped models
  // Per robot name: {"samples", "greedy_agreement"}: the share of the real
  // "before" steps where the transferred agent (new models, new quantisers,
  // carried values) takes the simulation agent's greedy action.
  nlohmann::json transfer_check = nlohmann::json::object();
  std::vector<nlohmann::json> agents;
  std::vector<TrialRecord> samples;  // a few "after" trials, for replays
};

// The real world's physics: MuJoCo with the [real] gap, or with [real]
// physics = "kinematic" the simulation's with the real ball.
std::unique_ptr<world::Physics> make_real_physics(const ExperimentConfig& cfg);
// The real environment: make_real_physics and rendered cameras ([real]
// camera = "analytic": the simulation's camera).
std::unique_ptr<env::Env> make_real_env(const ExperimentConfig& cfg, std::uint64_t seed);

// A robot's simulation state source as the real world's robots use it:
// with [learn] real_lookahead, fed its commands [real] latency_steps
// periods late and giving its models' prediction of the state in which a
// new command acts (delayed_action_source.h); otherwise `sim` itself.
std::unique_ptr<StateSource> real_world_source(const ExperimentConfig& cfg,
                                               std::unique_ptr<StateSource> sim);

// `sim`'s robots act (their sources keep per-trial state) but do not learn.
// Its steps go to `store` and are resumed from it (step_store.h).
RealResult run_real(const ExperimentConfig& cfg, std::uint64_t seed, SimulationResult& sim,
                    StepStore& store = no_checkpoint());

}  // namespace cvarl::experiment
