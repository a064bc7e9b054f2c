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
  // Generalisation over some of the quantiser's axes (beyond the paper; 0:
  // none). A step of `amount` on (cell, a) also moves (c', a) by
  // share x amount for every cell c' that differs from `cell` only on the
  // axes `shared_axes` (positions in dims). With share 0.5 this is exactly
  // linear Q on two one-hot features, the cell and the cell without those
  // axes, each stepped by alpha / 2: the coarse part learns from every
  // sibling's experience, so axes that split the experience (the goal's,
  // for the shoot module) cost little until they matter.
  double share = 0.0;
  std::vector<int> shared_axes;

  // A module with a zero table sized from the quantiser. Throws InputError
  // when dims and the quantiser's input size disagree or an index is negative.
  static Module make(std::string name, std::vector<int> dims, Quantiser quantiser,
                     QLearnerOptions options = {}, int num_actions = kNumActions);

  // The module's cell of the full state vector x (reads x[dims[j]]).
  int cell(const double* full_state) const { return quantiser.cell(full_state, dims.data()); }

  // Moves q(cell, a) by `amount` and its siblings by share x amount.
  void nudge(int cell, int a, double amount);
  // Calls f(c) for every cell c that differs from `cell` only on
  // shared_axes, `cell` itself included (no allocation).
  template <class F>
  void for_each_sibling(int cell, F&& f) const;
  std::vector<int> siblings(int cell) const;
  // Throws InputError when share is outside [0, 1], or shared_axes names an
  // axis twice or one the quantiser does not have (a grid quantiser only).
  void check_sharing(const std::string& where) const;
  // The largest index of the full state this module reads.
  int max_dim() const;

  // {"name", "dims", "quantiser", "q_table", "learner"}, and "share" and
  // "shared_axes" when share > 0 (absent: 0, as in files before them).
  nlohmann::json to_json(const std::string& where) const;
  static Module from_json(const nlohmann::json& j, const std::string& where);
};

template <class F>
void Module::for_each_sibling(int cell, F&& f) const {
  constexpr int kMax = 16;
  int stride[kMax], bins[kMax], digit[kMax];
  const int k = static_cast<int>(shared_axes.size());
  int base = cell;
  for (int j = 0; j < k; ++j) {
    const int ax = shared_axes[static_cast<size_t>(j)];
    int st = 1;
    for (int i = 0; i < ax; ++i) st *= quantiser.bins(i);
    stride[j] = st;
    bins[j] = quantiser.bins(ax);
    base -= ((cell / st) % bins[j]) * st;
    digit[j] = 0;
  }
  for (;;) {
    int c = base;
    for (int j = 0; j < k; ++j) c += digit[j] * stride[j];
    f(c);
    int j = 0;
    while (j < k && ++digit[j] == bins[j]) digit[j++] = 0;
    if (j == k) return;
  }
}

// The columns `dims` of `samples`, in that order (to fit a module's
// quantiser on the part of the state it reads). Throws InputError on an
// index outside the matrix.
Eigen::MatrixXd gather_columns(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                               const std::vector<int>& dims);

}  // namespace cvarl::learn
