// run_trials as a checkpointed step of the run (experiment/checkpoint.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cvarl/experiment/protocol.h"

namespace cvarl::experiment {

class StepStore;

// run_trials as the checkpointed step `step`: with no_checkpoint() exactly
// run_trials; with a checkpoint, a finished step is restored from its payload (its
// outcomes, the agents of its learning robots and up to `keep_records`
// recorded trials, all when negative), a step in progress continues from
// its last saved trial, and the state is saved every `every` trials and at
// the end. `env` is called only when trials are run. `record` must be empty.
std::vector<TrialOutcome> checkpointed_trials(
    StepStore& store, const std::string& step, const std::function<env::Env&()>& env,
    const world::WorldSpec& spec, Team& team, const std::vector<Behaviour>& behaviour,
    TrialOptions opt, int every, std::vector<TrialRecord>* record = nullptr, int keep_records = -1);

}  // namespace cvarl::experiment
