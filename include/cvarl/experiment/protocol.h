// The paper's protocol in the computer simulation (DESIGN phases 1-2 and
// the simulation half of 4): estimate (random actions, one CVA model per
// observer-target pair), learn in turn (passer with the shooter standing
// still, then the shooter with the passer frozen), evaluate; and the same
// learning harness and trial budget for each baseline.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cvarl/env/env.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/experiment/config.h"
#include "cvarl/experiment/results.h"
#include "cvarl/experiment/rollout.h"

namespace cvarl::experiment {

// A seed for trial `index` of phase `phase`, a pure function of the run seed.
std::uint64_t trial_seed(std::uint64_t run_seed, int phase, int index);

// Per robot: how its state is made and how it decides.
struct Team {
  std::vector<std::unique_ptr<StateSource>> sources;  // one per robot
  std::vector<std::unique_ptr<Agent>> agents;         // one per robot (null: random policy)
};

// The identified models of one world: models[observer][k] for the k-th
// modelled target of the observer (state_source.h's modelled_targets).
using ModelSet = std::vector<std::vector<sysid::Model>>;

struct Identification {
  ModelSet models;
  std::vector<Table1Row> rows;
};
Identification identify_all(const world::WorldSpec& spec, const std::vector<TrialRecord>& data,
                            const SysidConfig& cfg, const std::string& phase);

// Rows of state vectors obtained by replaying recorded trials through a source.
Eigen::MatrixXd replay_states(StateSource& source, int robot, const std::vector<TrialRecord>& data);

// How a robot behaves in a learning phase.
enum class Behaviour { Learn, Greedy, Still, Random, Explore };

struct TrialOptions {
  int trials = 0;
  std::uint64_t run_seed = 0;
  int phase = 0;                 // seeds trials independently per phase
  bool pass_ends_trial = false;  // the passer's phase stops a trial at a pass
  double eps_start = 0.0;        // epsilon of Learn robots, linear over the trials
  double eps_end = 0.0;
  double explore_rate = 0.0;       // semi-uniform random rate of Explore robots
  int hold_min = 1, hold_max = 8;  // Random robots' action holds
  double gamma = 0.99;             // discount of the rewards collected while an action is held
  int max_hold = 60;               // a decision is re-taken at least this often
  // Once the ball has been passed, passers that do not learn stop: they
  // first drive straight backwards (kActions[4]) for passer_back_steps
  // steps after the pass's step, clearing the shooter's way ([schedule]
  // real_passer_after_pass = "back"). false: they play on with their policy.
  bool passer_stops_after_pass = false;
  int passer_back_steps = 0;
  const char* label = "trials";
  // Resuming a phase (checkpoint.h): the outcomes of its trials
  // 0 .. size-1, already run; the run continues with the next trial.
  const std::vector<TrialOutcome>* resume = nullptr;
  // Called after every trial with the number of trials done and every
  // outcome so far (checkpoints are taken there).
  std::function<void(int, const std::vector<TrialOutcome>&)> after_trial;
};

// Runs trials with each robot behaving as `behaviour[r]`. Robots with an
// agent decide at decision points: when the agent's discrete state changes
// or max_hold steps have passed, and hold the action in between; Learn
// robots update on each decision transition (s, a, discounted r, s', k), with
// no bootstrap at a terminal step and bootstrapping at truncation. Records the trials when
// `record` is given. When resuming, runs trials opt.resume->size() ..
// opt.trials - 1 and returns the outcomes of all of them.
std::vector<TrialOutcome> run_trials(env::Env& env, Team& team,
                                     const std::vector<Behaviour>& behaviour,
                                     const TrialOptions& opt,
                                     std::vector<TrialRecord>* record = nullptr);

// What every trial of a run shares, from the config: the run's seed, the
// action hold of the semi-Markov decisions, the discount of held rewards and
// (in the real environment, [schedule] real_passer_after_pass) whether a
// passer that does not learn backs off and stops once it has passed.
TrialOptions base_trial_options(const ExperimentConfig& cfg, std::uint64_t seed, bool real = false);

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

class Checkpoint;

// The whole simulation protocol for one seed; with a checkpoint, its steps
// are saved and a resumed run continues from them (checkpoint.h). After the
// identification, the CVA robots and the baselines learn and are evaluated
// on up to `threads` threads, one method per thread at a time; the result
// is the same for every thread count.
SimulationResult run_simulation(const ExperimentConfig& cfg, std::uint64_t seed,
                                Checkpoint* checkpoint = nullptr, int threads = 1);

}  // namespace cvarl::experiment
