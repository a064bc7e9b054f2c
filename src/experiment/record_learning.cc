#include "cvarl/experiment/record_learning.h"

#include <stdexcept>

#include "cvarl/experiment/protocol.h"

namespace cvarl::experiment {

RecordLearningStats learn_from_records(Agent& agent, StateSource& source, int robot,
                                       const world::WorldSpec& spec,
                                       const std::vector<TrialRecord>& data,
                                       const RecordLearningOptions& opt) {
  const size_t r = static_cast<size_t>(robot);
  const bool passer = spec.robots.at(r).role == world::Role::Passer;
  RecordLearningStats stats;
  for (const TrialRecord& trial : data) {
    if (trial.empty()) continue;
    source.reset();
    bool active = false;
    int action = 0;
    std::uint64_t key = 0;
    int steps = 0;
    Eigen::VectorXd state;
    StepReward reward;
    double discount = 1;
    for (size_t t = 0; t < trial.size(); ++t) {
      const StepRecord& step = trial[t];
      source.observe(step.obs.at(r), step.state);
      const int a = action_index(step.actions.at(r));
      const std::uint64_t k = agent.key(source.state());
      if (!active || a != action || k != key || steps >= opt.max_hold) {
        if (active) {
          agent.learn(state, action, reward, source.state(), false, steps);
          ++stats.transitions;
        }
        active = true;
        action = a;
        key = k;
        steps = 0;
        state = source.state();
        reward = {};
        discount = 1;
      }
      source.commit(step.actions[r]);
      ++steps;
      ++stats.steps;
      const StepReward got = split_reward(spec, robot, step.events);
      reward.task += discount * got.task;
      reward.collision += discount * got.collision;
      discount *= opt.gamma;
      const bool terminal = step.terminated || (opt.pass_ends_trial && passer && step.events.pass);
      const bool last = t + 1 == trial.size();
      if (terminal || step.truncated || last) {
        if (terminal) {
          agent.learn(state, action, reward, state, true, steps);
        } else {
          if (step.next_obs.size() <= r) {
            throw std::invalid_argument(
                "learn_from_records: a truncated trial's last step has no next observation");
          }
          source.observe(step.next_obs[r], step.next_state);
          agent.learn(state, action, reward, source.state(), false, steps);
        }
        ++stats.transitions;
        agent.end_trial();
        break;
      }
    }
  }
  return stats;
}

}  // namespace cvarl::experiment
