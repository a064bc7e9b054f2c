// Running trials in an environment: the random behaviour of the estimating
// phase, recording what every robot did and saw, and the per-trial outcome
// counted in the paper's Table 2 (shooting and passing success, collisions,
// steps).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "cvarl/core/random.h"
#include "cvarl/env/env.h"
#include "cvarl/sysid/dataset.h"

namespace cvarl::experiment {

// What happened in one trial.
struct TrialOutcome {
  bool goal = false;
  bool pass = false;
  // At least one of the trial's passes was clean (world::Events::clean_pass:
  // from in front of the shooter's camera, off no wall; docs/protocol.md, "Passes").
  bool clean_pass = false;
  bool collision = false;  // at least one robot-robot collision
  int steps = 0;
  // For telling where the shooting is lost (Ending below):
  bool ball_out = false;            // the referee called the ball out (the trial ended)
  bool ball_escaped = false;        // at the last step the ball's centre was outside the walls
  bool touched_after_pass = false;  // a shooter touched the ball in a step after the pass
  // After the pass, a shooter stood within kStillRadius of one spot for
  // kStillSteps consecutive steps (docs/protocol.md, "Shooters standing
  // still"): in the real world, a robot pressed against a wall or pinning
  // the ball there. (Before the pass a shooter may wait for it.)
  bool shooter_still = false;
  // Steps in which a shooter was pressed against a wall (world::Contacts::
  // robots_at_wall), at any time in the trial.
  int shooter_wall_steps = 0;
  // A robot-robot collision in a step after the one with the pass (of those
  // counted in `collision`: where the real world's collisions happen).
  bool collision_after_pass = false;
  // Steps after which the ball's centre was within kBallWallMargin of a
  // wall line (corners included), and of two (a corner): where a trial's
  // play went on. A ball beyond a wall line (it left the field) counts too.
  int ball_wall_steps = 0;
  int ball_corner_steps = 0;
  // accumulate's bookkeeping for shooter_still, per robot: where it stopped
  // and for how many steps it has stayed there.
  struct StillSpot {
    double x = 0, y = 0;
    int steps = 0;
  };
  std::vector<StillSpot> still{};
};
inline constexpr double kStillRadius = 0.03;    // m
inline constexpr int kStillSteps = 100;         // control steps (10 s at 0.1 s)
inline constexpr double kBallWallMargin = 0.3;  // m, ball centre to a wall line

// How a trial ended, one of these for every trial, in this order of
// precedence (docs/protocol.md, "How the trials ended"): a goal; the ball
// called out; the ball outside the walls at the step limit (it left the
// field over a wall, which only MuJoCo's ball can); no pass by the step
// limit; a pass, and no shooter touched the ball after it; a pass, a
// shooter touched the ball after it, and no goal. (A trial ended by the
// pass itself, as in the passer's learning turn, counts with the last two.)
enum class Ending { Goal, BallOut, BallEscaped, NoPass, UntouchedAfterPass, TouchedNoGoal };
inline constexpr int kNumEndings = 6;
Ending ending(const TrialOutcome& o);
// The name of an ending in results.json ("goal", "ball_out", ...).
const char* ending_name(Ending e);

// Table 2's metrics over a set of trials, and how they ended.
struct Evaluation {
  int trials = 0;
  int shoot_success = 0;
  int pass_success = 0;
  int clean_pass = 0;  // trials with TrialOutcome::clean_pass, of the pass_success
  int collisions = 0;
  double avg_steps = 0;
  std::array<int, kNumEndings> endings{};  // trials per Ending, summing to `trials`
  int shooter_still = 0;                   // trials with TrialOutcome::shooter_still
  int shooter_wall_steps = 0;              // TrialOutcome::shooter_wall_steps, summed
  int collisions_after_pass = 0;           // trials with TrialOutcome::collision_after_pass
  int ball_wall_steps = 0;                 // TrialOutcome::ball_wall_steps, summed
  int ball_corner_steps = 0;               // TrialOutcome::ball_corner_steps, summed
};
Evaluation summarise(const std::vector<TrialOutcome>& outcomes);
// Adds one step's result to `outcome`: `r` and the world's state after the
// step, whose spec gives the roles.
void accumulate(TrialOutcome& outcome, const env::StepResult& r, const world::WorldSpec& spec,
                const world::WorldState& state);

// One step of one trial as the robots lived it.
struct StepRecord {
  std::vector<world::Observation> obs;  // what each robot saw at t
  world::WorldState state;              // the true state at t
  std::vector<world::Action> actions;   // u(t) of each robot
  // The step's outcome (t -> t+1): its events and whether it ended the trial.
  world::Events events;
  bool terminated = false;
  bool truncated = false;
};
using TrialRecord = std::vector<StepRecord>;
// Fills the outcome of `step` from the step's result `r`.
void record_outcome(StepRecord& step, const env::StepResult& r);

// The estimating phase's behaviour: each robot holds a uniformly drawn
// action for a uniformly drawn hold_min..hold_max steps.
class RandomHoldPolicy {
 public:
  RandomHoldPolicy(int robots, int hold_min, int hold_max);
  void reset();
  void act(std::mt19937_64& rng, std::vector<world::Action>& out);

 private:
  int hold_min_, hold_max_;
  std::vector<world::Action> current_;
  std::vector<int> left_;
};

// The index of `a` in world::kActions (the Q tables' action index).
int action_index(const world::Action& a);

// Runs `trials` random-action trials, seeded `seed`, `seed+1`, ..., recording each.
std::vector<TrialRecord> record_random_trials(env::Env& env, int trials, std::uint64_t seed,
                                              int hold_min, int hold_max, const char* label);

// The identification data of one observer-target pair: the observer's own
// actions as inputs and the target's features as outputs. Each run of
// consecutive steps in which the target is in view becomes one episode, so
// no CVA window mixes real features with the out-of-view encoding; runs
// shorter than `min_run` steps are dropped. (While a target is out of view
// the online estimator predicts open-loop, see state_source.h.)
sysid::Dataset pair_dataset(const std::vector<TrialRecord>& trials, int observer, int target_index,
                            int min_run = 1);

}  // namespace cvarl::experiment
