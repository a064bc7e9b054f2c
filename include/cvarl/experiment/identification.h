// The estimating phase's result: one CVA model per observer-target pair
// identified from recorded trials (identify_all), and the state vectors a
// source gives when recorded trials are replayed through it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cvarl/experiment/config.h"
#include "cvarl/experiment/results.h"
#include "cvarl/experiment/rollout.h"
#include "cvarl/experiment/state_source.h"
#include "cvarl/sysid/model.h"

namespace cvarl::experiment {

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

}  // namespace cvarl::experiment
