// Learning from recorded trials ([learn] real_replay): a robot's agent
// lives recorded trials again, decision by decision, and learns from them
// as run_trials' Learn robots do. The paper's real robots "improve the
// action value function again based on the obtained real data" (Sec. 5.2):
// here the 100 "before" trials, which otherwise only re-identify the models.
#pragma once

#include <vector>

#include "cvarl/experiment/agent.h"
#include "cvarl/experiment/rollout.h"
#include "cvarl/experiment/state_source.h"
#include "cvarl/world/spec.h"

namespace cvarl::experiment {

struct RecordLearningOptions {
  double gamma = 0.99;  // discount of the rewards collected while an action is held
  int max_hold = 10;    // as TrialOptions::max_hold
  // A pass ends the trial for this robot (the passer's learning phase).
  bool pass_ends_trial = false;
};

struct RecordLearningStats {
  long transitions = 0;  // agent.learn() calls
  long steps = 0;        // recorded steps replayed
};

// Robot `robot`'s decisions in `data` replayed through `source` (reset at
// each trial) and learned by `agent`: a decision starts where the recorded
// action changes, the agent's discrete state changes or max_hold steps have
// passed (run_trials' rule, so an on-policy record gives its transitions
// back); it is learned at the next decision with the discounted rewards in
// between (split_reward), without a bootstrap where the trial ended
// (a goal, the ball out, or a pass when pass_ends_trial) and from the
// recorded last observation where it was truncated. end_trial() after each
// trial. A record without next_obs on a truncated trial's last step throws
// std::invalid_argument.
RecordLearningStats learn_from_records(Agent& agent, StateSource& source, int robot,
                                       const world::WorldSpec& spec,
                                       const std::vector<TrialRecord>& data,
                                       const RecordLearningOptions& opt);

}  // namespace cvarl::experiment
