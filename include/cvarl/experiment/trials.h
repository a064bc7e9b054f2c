// Running trials in a learning or evaluation phase: the per-trial seeds,
// the team of state sources and agents, each robot's behaviour, the trial
// options (and the run-wide ones from the config) and run_trials.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "cvarl/env/env.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/experiment/config.h"
#include "cvarl/experiment/rollout.h"
#include "cvarl/experiment/state_source.h"

namespace cvarl::experiment {

// A seed for trial `index` of phase `phase`, a pure function of the run seed.
std::uint64_t trial_seed(std::uint64_t run_seed, int phase, int index);

// Per robot: how its state is made and how it decides.
struct Team {
  std::vector<std::unique_ptr<StateSource>> sources;  // one per robot
  std::vector<std::unique_ptr<Agent>> agents;         // one per robot (null: random policy)
};

// How a robot behaves in a learning phase. Scripted robots play their
// role's scripted policy from the true state in every phase (goalkeepers:
// env/keeper_policy.h); they neither look nor learn.
enum class Behaviour { Learn, Greedy, Still, Random, Explore, Scripted };

// Whether robot `robot` plays a scripted policy instead of learning: the
// goalkeepers. The protocol identifies no models for it and gives it no agent.
bool is_scripted(const world::WorldSpec& spec, int robot);
// One behaviour per robot: Scripted for the scripted robots, `others` for the rest.
std::vector<Behaviour> scene_behaviour(const world::WorldSpec& spec, Behaviour others);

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

}  // namespace cvarl::experiment
