// The experiment config: one TOML file (configs/paper.toml is the default)
// with the top-level tables [world] (world/spec.h), [real] (world/real_spec.h),
// [sysid], [learn], [schedule], [evaluation] and [baselines] (below). Every
// key is checked: unknown keys and bad values are InputError naming the key.
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"

namespace cvarl::experiment {

// [sysid]: the estimating phase and the identification.
struct SysidConfig {
  int estimate_trials = 30;  // random-action trials in the estimating phase
  int max_lag = 6;           // history length l is searched in 1..max_lag
  int max_order = 8;         // state order n is searched in 1..max_order
  // Fixed by the method (not config keys). A random action of the
  // estimating phase is held for hold_min..hold_max steps. The models are
  // identified by the scan method (every (l, n), the state regression's
  // log|R|, the lag-price rule; docs/sysid.md): the learners are measured
  // on its models (docs/experiments.md).
  static constexpr int hold_min = 1;
  static constexpr int hold_max = 8;
};

// [learn]: Q-learning and modular RL (docs/learning.md documents each).
struct LearnConfig {
  // Fixed by the method (not config keys): the visit-count learning rate
  // alpha = max(alpha_min, (1 + visits)^-alpha_power); epsilon-greedy
  // exploration decaying linearly from epsilon_start to epsilon_end over a
  // learning turn; the leading axes_per_target CVA axes of each target
  // (priority order) are a module's candidates.
  static constexpr double alpha_min = 0.05;
  static constexpr double alpha_power = 0.6;
  static constexpr double epsilon_start = 0.3;
  static constexpr double epsilon_end = 0.05;
  static constexpr int axes_per_target = 3;

  double gamma = 0.99;        // discount per control step
  double explore_real = 0.2;  // semi-uniform exploration in the real environment (paper: 20 %)
  int bins = 4;               // equal-frequency bins per continuous state axis
  // Of those, a module keeps the leading axes whose lag-1 autocorrelation
  // over the in-view estimating data is at least this (at least one axis);
  // an axis below it flickers from step to step, mostly noise. -1: every axis.
  double min_autocorrelation = 0.9;
  // The shoot module reads at most this many of the goal's axes besides its
  // visibility entry; -1: it does not read the goal at all.
  int goal_axes = -1;
  // Semi-Markov decisions (Asada et al.'s answer to the state-action
  // deviation problem): a robot holds its action until its discrete state
  // changes or max_hold steps pass; one Q update per decision with gamma^k.
  // A decision held max_hold steps in an unchanged state is taken again.
  int max_hold = 60;
  // Modular coordination (learn/modular_agent.h): a module accepts an action
  // that costs it at most its margin. margin_relative = false: the margin is
  // `margin` in units of a goal for every module; true: each module's margin
  // is `margin` times the mean spread (max - min) of its learned rows, so a
  // module whose values differ little still objects to a bad action.
  double margin = 0.5;
  bool margin_relative = true;
  // Watkins' Q(lambda) for the module updates (learn/eligibility_traces.h);
  // 0 is equation (3) alone.
  double lambda = 0.9;
  // Watkins' Q(lambda) in the re-learning area; 0: equation (3) there.
  double relearn_lambda = 0.9;
  // The real robots' estimators are fed each command as it acts, [real]
  // latency_steps late, and each robot decides on its models' prediction of
  // the state in the period its command will act in (experiment/
  // delayed_action_source.h). false: the paper's, deciding on the state
  // estimated now.
  bool real_lookahead = true;
  // How the real environment's agents take the simulation's over
  // (experiment/transfer.cc): "keep", the simulation's models keep making
  // the state and its agents re-learn as they are (the re-identified models
  // give Table 1 and the swap check); "mode", the paper's: the re-identified
  // models make the state, and each new cell takes the action values of the
  // old cell most of its samples come from (learn/value_transfer.h).
  std::string transfer = "keep";
};

// [schedule]: learning in turn (paper Fig. 2).
struct ScheduleConfig {
  int passer_trials = 1500;   // passer learns, shooter stands still
  int shooter_trials = 1500;  // shooter learns, passer plays its frozen policy
  int curve_window = 50;      // trials per point of the learning curves
  int relearn_trials = 60;    // re-learning trials per robot in the real environment
  // Independent learners per robot's turn in the simulation (the same
  // untrained agent, other trial seeds); the one with the best score over
  // restart_trials greedy validation trials goes on: its task successes
  // minus restart_collision_weight (fixed) per trial with a collision. Every method
  // of the comparison gets the same. 1: the paper's single learner. With
  // passer_again_trials > 0 the shooter's learners are validated again
  // after the passer's second turn and chosen by the sum of both scores.
  int restarts = 12;
  int restart_trials = 200;
  static constexpr double restart_collision_weight = 2.0;
  // "We repeat this": > 0 gives the passer a second turn of this many
  // trials after the shooter's, with the shooter playing greedily and the
  // trials running on after a pass (to a goal or the step limit), so it
  // learns what to do once it has passed; its modules keep learning too
  // (Agent::keep_modules_learning). 0: one turn each.
  int passer_again_trials = 500;
  // What a real passer that does not learn does once it has passed: "play"
  // (it goes on with its learned policy, as in the simulation: the paper's
  // "other robots execute actions based on the strategies which are
  // acquired previously") or "back" (it drives straight backwards for
  // passer_back_steps (fixed) steps, out of the shooter's way, then stands still).
  std::string real_passer_after_pass = "back";
  static constexpr int passer_back_steps = 20;
};

// [evaluation]
struct EvaluationConfig {
  int sim_trials = 100;
  int real_before_trials = 100;
  int real_after_trials = 50;
};

// [baselines]: the comparison methods run on the same harness and budget.
struct BaselinesConfig {
  std::vector<std::string> methods = {"raw", "window", "true_state", "random"};
  int window = 2;  // window-Q: the last `window` observations and actions
};

struct ExperimentConfig {
  std::string source;  // the file it came from
  world::WorldSpec world;
  world::RealSpec real;  // [real], checked at load even for --world sim
  SysidConfig sysid;
  LearnConfig learn;
  ScheduleConfig schedule;
  EvaluationConfig evaluation;
  BaselinesConfig baselines;
  toml::table raw;  // the parsed document, for [real] and for the run directory
};

ExperimentConfig load_experiment_config(const std::filesystem::path& path);
ExperimentConfig experiment_config_from_toml(const toml::table& root, const std::string& source);

}  // namespace cvarl::experiment
