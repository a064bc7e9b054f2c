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
  int estimate_trials = 40;  // random-action trials in the estimating phase
  int hold_min = 1;          // a random action is held for hold_min..hold_max steps
  int hold_max = 8;
  int max_lag = 6;    // history length l is searched in 1..max_lag
  int max_order = 8;  // state order n is searched in 1..max_order
};

// [learn]: Q-learning and modular RL (learn/ documents each).
struct LearnConfig {
  double gamma = 0.95;         // discount
  double alpha_min = 0.02;     // learning-rate floor of the visit-count schedule
  double alpha_power = 0.6;    // alpha = max(alpha_min, visits^-power)
  double epsilon_start = 0.3;  // epsilon-greedy exploration while learning
  double epsilon_end = 0.05;
  double explore_real = 0.2;  // semi-uniform exploration in the real environment
  int bins = 3;               // equal-frequency bins per state axis
  int axes_per_target = 3;    // leading CVA axes kept per target (priority order)
  // Of those, a module keeps the leading axes whose lag-1 autocorrelation
  // over the in-view estimating data is at least this (at least one axis);
  // an axis below it flickers from step to step, mostly noise (agents.cc).
  double min_autocorrelation = -1.0;  // -1: keep every axis
  // The shoot module reads at most this many of the goal's axes besides its
  // visibility entry; -1: it does not read the goal at all.
  int goal_axes = 60;
  // Beyond the paper: a step of the shoot module also moves the cells that
  // differ only in the goal's entries by this share of it (learn/module.h;
  // 0.5 is linear Q on the cell and on the cell without the goal), so the
  // goal splits the experience only where it changes the values.
  double goal_share = 0.0;
  // The ball's predicted motion (experiment/state_source.h): > 0 adds to the
  // CVA state, per target, the model's predicted feature change over this
  // many steps, and the task module reads the ball's in motion_bins
  // equal-frequency bins. 0: no motion entry (the paper's state).
  int motion_horizon = 0;
  int motion_bins = 3;
  // Beyond the paper: every robot's state gains a proprioceptive entry, 1
  // while it is blocked (experiment/blocked_source.h), read by its task
  // module.
  bool blocked_entry = false;
  // Beyond the paper: in the real world every robot's state estimator is
  // fed the command that acts now, [real] latency_steps old
  // (experiment/delayed_action_source.h).
  bool real_action_delay = false;
  // Beyond the paper: as real_action_delay, and each robot chooses its
  // command on its models' prediction of the state in the period the
  // command will act (with_action_delay's look_ahead; docs/learning.md).
  bool real_lookahead = false;
  // Semi-Markov decisions (Asada et al.'s answer to the state-action
  // deviation problem): a robot holds its action until its discrete state
  // changes or max_hold steps pass; one Q update per decision with gamma^k.
  int max_hold = 10;
  // A decision that has held max_hold steps with its discrete state
  // unchanged (a robot stuck against a wall, or turning with nothing in
  // view) is taken again: "greedy" by the agent as any other decision;
  // "random": by a uniformly random action (beyond the paper; session 11).
  std::string stuck_action = "greedy";
  // The same for the real environment's trials (default: stuck_action).
  // MuJoCo's robots stall at walls the simulation's slide along (docs/real.md).
  std::string real_stuck_action = "greedy";
  // Modular coordination (learn/modular_agent.h): a module accepts an action
  // that costs it at most its margin. margin_relative = false: the margin is
  // `margin` in units of a goal for every module; true: each module's margin
  // is `margin` times the median spread (max - min) of its learned rows, so
  // a module whose values differ little still objects to a bad action.
  double margin = 0.05;
  bool margin_relative = false;
  // The spread statistic of relative margins: "median" or "mean" over the
  // learned rows. A module whose values are flat in most cells (collision
  // avoidance: stopping is safe almost everywhere) has a median spread near
  // 0, so a median margin makes it object to value noise (docs/learning.md).
  std::string margin_spread = "median";
  // Q(lambda) for the module and table updates (learn/eligibility_traces.h);
  // 0 is equation (3) alone.
  double lambda = 0.0;
  // Q(lambda) in the re-learning area (the same kind of traces); 0: the
  // re-learning table learns by equation (3) alone.
  double relearn_lambda = 0.0;
  // The real environment's re-learning: false (the paper's reading) learns
  // the re-learning area only, the module tables stay as transferred; true:
  // the modules keep learning too, each from its own reward, so the shoot
  // module can adapt to the real camera (experiment/transfer.cc).
  bool relearn_modules = false;
  // How long a module's transition lasts (beyond the paper; session 16).
  // "combined": one transition per decision of the robot, which ends when
  // the combined discrete state (every module's cell) changes, so a module
  // whose own cell stays the same bootstraps from itself whenever another
  // module's cell changes. "own": each module's transition lasts while its
  // own cell and the action stay the same (Asada's rule per module), and
  // learns gamma^k over all of it (docs/learning.md, "Module holds").
  std::string module_holds = "combined";
  // The real environment (beyond the paper's wording, "improve the action
  // value function again based on the obtained real data"): before the
  // re-learning trials, each robot's transferred agent learns this many
  // passes over the 100 "before" trials' records (record_learning.h), as
  // its re-learning would from them. 0: the records only re-identify.
  int real_replay = 0;
  // "naive" traces are never cut; "watkins" cuts them after an action that
  // is not the table's own greedy choice (learn/eligibility_traces.h).
  std::string traces = "naive";
  // How the real environment's agents take the simulation's values over
  // (learn/value_transfer.h): "mean" of the old rows a new cell covers, or
  // "mode", the row of the old cell most of its samples come from; "keep":
  // no new state at all, the simulation's models and agents go on
  // (experiment/transfer.cc); "requantise": as keep, with the agents'
  // quantiser edges refitted on the real data (Agent::requantise).
  std::string transfer = "mean";
};

// [schedule]: learning in turn (paper Fig. 2).
struct ScheduleConfig {
  int passer_trials = 1500;   // passer learns, shooter stands still
  int shooter_trials = 1500;  // shooter learns, passer plays its frozen policy
  int curve_window = 50;      // trials per point of the learning curves
  int relearn_trials = 300;   // re-learning trials in the real environment
  // Independent learners per robot's turn in the simulation (the same
  // untrained agent, other trial seeds); the one with the best score over
  // restart_trials greedy validation trials goes on: its task successes
  // minus restart_collision_weight per trial with a collision (0.3: the
  // learning reward's). 1: the paper's single learner. Every method of the
  // comparison gets the same.
  int restarts = 1;
  // The shooter's turn alone: this many learners instead of `restarts`
  // (0: as `restarts`). Beyond the paper (session 21): fewer, longer
  // learners at the same cost (restarts x shooter_trials).
  int shooter_restarts = 0;
  int restart_trials = 50;
  double restart_collision_weight = 0.3;
  // When the shooter's learner is chosen: "first", by its validation right
  // after its turn (the passer of the first turn playing); "final", once
  // more after the passer's second turn, every learner validated with that
  // passer, the evaluation's partner (needs restarts > 1 and
  // passer_again_trials > 0; otherwise the same as "first"); "pooled": as
  // "final", each learner scored over both of its validations.
  std::string shooter_choice = "first";
  // An instrument for the choice: every shooter learner (restarts > 1) also
  // plays the evaluation's trials with the final passer; results.json's
  // `restarts` lists them as robot "shooter_eval". Costs restarts x
  // [evaluation] sim_trials trials per method.
  bool evaluate_learners = false;
  // The real world's choice among the shooter's learners (beyond the paper,
  // session 21): 1 (off) keeps the simulation's choice; K > 1 carries the
  // K best of them (by the simulation's choice score, its chosen one first)
  // to the real world, where after the "before" trials each plays
  // real_choice_trials greedy trials and the best by the same score (shots -
  // restart_collision_weight x trials with a collision; a tie keeps the
  // earlier) goes on to the re-learning and the "after" trials. With fewer
  // than K learners all of them play; with one learner (restarts and
  // shooter_restarts 1) there is nothing to choose and the key does nothing.
  int real_choice = 1;
  int real_choice_trials = 20;
  // The learners of the shooter's turn: shooter_restarts, or restarts.
  int shooter_learners() const { return shooter_restarts > 0 ? shooter_restarts : restarts; }
  // What a passer that does not learn does once it has passed: "stop" (its
  // learned task is over: it stands still) or "play" (it goes on with its
  // learned policy, the paper's "other robots execute actions based on the
  // strategies which are acquired previously"), in every phase of the
  // simulation (and of the real environment unless real_passer_after_pass
  // says otherwise).
  std::string passer_after_pass = "stop";
  // The same in the real environment's trials (read after
  // passer_after_pass, which is its default).
  std::string real_passer_after_pass = "stop";
  // "back" (either key): the passer drives straight backwards for
  // passer_back_steps steps after its pass, out of the shooter's way, then
  // stops (beyond the paper; docs/real.md, session 23).
  int passer_back_steps = 10;
  // "We repeat this": > 0 gives the passer a second turn of this many
  // trials after the shooter's, with the shooter playing greedily and the
  // trials running on after a pass (to a goal or the step limit), so it
  // learns what to do once it has passed; its modules keep learning too
  // (Agent::keep_modules_learning). 0: one turn each.
  int passer_again_trials = 0;
};

// [evaluation]
struct EvaluationConfig {
  int sim_trials = 100;
  int real_before_trials = 100;
  int real_after_trials = 50;
  // Semi-uniform exploration during the "after learning" trials (0: greedy;
  // the "before" trials always explore with [learn] explore_real).
  double real_after_explore = 0.0;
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
