// The whole simulation protocol for one seed (run_simulation) and what it
// returns: the identification, each method's restarts, evaluation, curves
// and agents, and the choice among a turn's learners (learner_score).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cvarl/experiment/config.h"
#include "cvarl/experiment/identification.h"
#include "cvarl/experiment/results.h"
#include "cvarl/experiment/rollout.h"
#include "cvarl/experiment/step_store.h"
#include "cvarl/experiment/trials.h"

namespace cvarl::experiment {

// The phases of the simulation's trials (trial_seed): the estimating
// phase, the passer's and the shooter's turns, the evaluation, the passer's
// second turn and the shooter's final validation.
inline constexpr int kPhaseEstimate = 1;
inline constexpr int kPhasePasser = 2;
inline constexpr int kPhaseShooter = 3;
inline constexpr int kPhaseEvaluate = 4;
inline constexpr int kPhasePasserAgain = 5;
inline constexpr int kPhaseShooterFinal = 6;

// A learner's score in the choice among a turn's learners: its task successes
// (shots for a shooter, passes for a passer) - collision_weight per trial
// with a collision.
double learner_score(world::Role role, const Evaluation& v, double collision_weight);

// One learner of a robot's turn under [schedule] restarts > 1: its greedy
// validation trials and their score (task successes -
// [schedule] restart_collision_weight x trials with a collision).
struct RestartResult {
  std::string robot;  // "passer" or "shooter"
  int learner = 0;
  Evaluation validation;
  double score = 0;
};

struct MethodResult {
  std::string method;
  std::vector<RestartResult> restarts;  // empty when restarts = 1
  Evaluation evaluation;
  std::vector<Curve> curves;
  std::vector<nlohmann::json> agents;  // per robot (null when it had none)
  std::vector<std::string> agent_notes;
  std::vector<TrialRecord> samples;  // the first evaluation trials, for replays
};

struct SimulationResult {
  Identification identification;
  MethodResult cva;
  std::vector<MethodResult> comparison;  // baselines
  Team team;                             // the paper's learned robots
  std::vector<TrialRecord> estimate_data;
};

// The whole simulation protocol for one seed; its steps go to `store`, and
// a resumed run continues from the steps the store holds (step_store.h). After the
// identification, the CVA robots and the baselines learn and are evaluated
// on up to `threads` threads, one method per thread at a time; the result
// is the same for every thread count.
SimulationResult run_simulation(const ExperimentConfig& cfg, std::uint64_t seed,
                                StepStore& store = no_checkpoint(), int threads = 1);

}  // namespace cvarl::experiment
