// Module: one behaviour of modular reinforcement learning (e.g. "shoot" or
// "avoid collision"): a Q function on the part of the robot's state vector
// it needs.
//
// A module reads the dimensions `dims` of the full state vector (for
// instance the ball's and the goal's CVA states for the task module, the
// other robot's for the collision module), quantises them with its own
// Quantiser, and keeps its own QTable and QLearner (visit counts). It is
// learned on its own, in a separate pass with its own reward (the task
// reward or the collision reward), before the modules are coordinated by a
// ModularAgent.
//
//   Eigen::MatrixXd part = gather_columns(states, dims);   // fit on its dims
//   Module task = Module::make("shoot", dims, Quantiser::fit(part, qopt), lopt);
//   int c = task.cell(x.data());                           // x: full state
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cvarl/learn/q_learner.h"
#include "cvarl/learn/q_table.h"
#include "cvarl/learn/quantiser.h"

namespace cvarl::learn {

struct Module {
  std::string name;
  std::vector<int> dims;  // indices into the full state, one per quantiser input
  Quantiser quantiser;    // input_dim() == dims.size()
  QTable q;               // num_states() == quantiser.num_cells()
  QLearner learner;       // this module's own visit counts and schedule

  // A module with a zero table sized from the quantiser. Throws InputError
  // when dims and the quantiser's input size disagree or an index is negative.
  static Module make(std::string name, std::vector<int> dims, Quantiser quantiser,
                     QLearnerOptions options = {}, int num_actions = kNumActions);

  // The module's cell of the full state vector x (reads x[dims[j]]).
  int cell(const double* full_state) const { return quantiser.cell(full_state, dims.data()); }

  // Moves q(cell, a) by `amount` (a trace's share of a TD error).
  void nudge(int cell, int a, double amount) { q.value(cell, a) += amount; }
  // The largest index of the full state this module reads.
  int max_dim() const;

  // {"name", "dims", "quantiser", "q_table", "learner"}.
  nlohmann::json to_json(const std::string& where) const;
  static Module from_json(const nlohmann::json& j, const std::string& where);
};

// The columns `dims` of `samples`, in that order (to fit a module's
// quantiser on the part of the state it reads). Throws InputError on an
// index outside the matrix.
Eigen::MatrixXd gather_columns(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                               const std::vector<int>& dims);

}  // namespace cvarl::learn
