// ModularAgent: modular reinforcement learning (Uchibe, Asada and Hosoda
// 1996, the paper's ref. [7]; Section 4.2 of the paper): N behaviour modules
// (a task module and a collision-avoidance module for each robot) learned
// separately, then coordinated over their combined state space.
//
// The combined state of a full state vector x is the tuple of the modules'
// cells (c_0, ..., c_{N-1}); its index is mixed-radix, module 0 fastest.
// The combined space is split into exclusive areas from the modules' action
// values (their Q tables are frozen once coordination starts):
//
//   Module j *accepts* action a in its cell c_j when
//       max_u Q_j(c_j, u) - Q_j(c_j, a) <= margin_j,
//   i.e. a costs module j at most margin_j of value. A module that is
//   indifferent in c_j (max - min <= margin_j) accepts every action.
//
//   Module i is *applicable* when every other module accepts its greedy
//   action g_i = argmax_u Q_i(c_i, u) (lowest index on ties).
//
//   X_i   (no-more-learning area of module i): some module is applicable;
//         among the applicable ones, i is the one with the largest spread
//         max_u Q_i - min_u Q_i (the module that cares most), ties to the
//         lowest index. The agent executes g_i and learns nothing there.
//   X_rl  (re-learning area): no module is applicable: the modules compete.
//
// The area is a pure function of the combined state and the frozen module
// tables, so it is computed on the fly (N x A comparisons) for any combined
// state, visited or not; count_areas_*() summarise it over the whole
// product space or over sampled states.
//
// Re-learning: a Q table over X_rl only, stored sparsely (combined index ->
// row), learned by equation (3) with the combined reward (task + collision).
// A row is created on the first update of its state with the initial values
//     Q_rl(x, a) = sum_j Q_j(c_j, a),
// the value of action a if the modules' rewards simply add. The bootstrap
// value of a next state x' is
//     x' in X_rl:  max_a Q_rl(x', a)     (initial values until it is learned)
//     x' in X_i:   sum_j Q_j(c'_j, g_i), the same sum evaluated at the action
//                  the no-more-learning area executes,
// so the re-learned values start from, and stay tied to, the values of the
// no-more-learning areas around them.
//
// Training loop, after the separate module passes (update_module() with each
// module's own reward):
//
//   ModularAgent agent(std::move(modules), CoordinationOptions{});
//   for each trial:
//     for each step:
//       auto d = agent.decide(x.data(), explorer, rng);   // a = d.action
//       ... step the world -> x2, r_task + r_collision, end ...
//       agent.update_relearn(x.data(), d.action, r, x2.data(), end);
//   act_greedy(x) for evaluation.
//
// Nothing here allocates per step except the first update of a new
// re-learning state (one hash-map insertion).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "cvarl/learn/explorer.h"
#include "cvarl/learn/module.h"
#include "cvarl/learn/q_learner.h"

namespace cvarl::learn {

// The area index of the re-learning area X_rl (no-more-learning areas are
// numbered by module, 0 .. N-1).
inline constexpr int kRelearnArea = -1;

struct CoordinationOptions {
  // Value a module tolerates losing to accept another module's action, in
  // the units of its Q values (a goal is worth 1).
  double margin = 0.05;
  // Per-module margins; when non-empty it must have one entry per module and
  // replaces `margin`.
  std::vector<double> module_margins;
  // Discount and learning rate of the re-learning table.
  QLearnerOptions relearn;

  nlohmann::json to_json() const;
  static CoordinationOptions from_json(const nlohmann::json& j, const std::string& where);
};

// How many combined states fall in each area.
struct AreaCounts {
  std::vector<std::int64_t> module;  // |X_i| per module
  std::int64_t relearn = 0;          // |X_rl|
  std::int64_t total = 0;
};

// What act() decided, and why.
struct Decision {
  int action = 0;
  int area = kRelearnArea;  // module index or kRelearnArea
  bool explored = false;    // the explorer's random branch was taken
};

class ModularAgent {
 public:
  // At most this many modules (the per-step buffers live on the stack).
  static constexpr int kMaxModules = 8;

  ModularAgent() = default;
  // Throws InputError when there are no or too many modules, their action
  // counts differ, or the margins are malformed.
  ModularAgent(std::vector<Module> modules, CoordinationOptions options = {});

  int num_modules() const { return static_cast<int>(modules_.size()); }
  int num_actions() const { return num_actions_; }
  Module& module(int i) { return modules_[static_cast<size_t>(i)]; }
  const Module& module(int i) const { return modules_[static_cast<size_t>(i)]; }
  // The index of the module named `name`, or -1.
  int find_module(const std::string& name) const;
  const CoordinationOptions& options() const { return options_; }
  // Replaces the per-module margins (one finite value >= 0 per module; kept
  // in options().module_margins, so they are saved with the agent). Throws
  // InputError otherwise.
  void set_margins(const std::vector<double>& margins);
  // The mean of max_u Q_i - min_u Q_i over module i's cells that were
  // visited at least once; 0 when no cell was learned.
  double mean_spread(int i) const;

  // One past the largest full-state index any module reads.
  int min_state_dim() const { return min_state_dim_; }

  // ---- (1) separate learning passes -------------------------------------
  // Equation (3) on module i's own table from full states x -> x_next with
  // that module's reward. Returns the TD error.
  double update_module(int i, const double* x, int a, double r, const double* x_next, StepEnd end,
                       int steps = 1);
  // An action from module i alone (for its learning pass).
  int act_module(int i, const double* x, const Explorer& explorer, std::mt19937_64& rng) const;

  // ---- (2) classification -----------------------------------------------
  // The modules' cells of x (num_modules() values written to `cells`).
  void cells(const double* x, int* cells) const;
  std::uint64_t combined_index(const int* cells) const;
  std::uint64_t num_combined_states() const { return num_combined_; }
  // The area of a combined state / of a full state.
  int area_of_cells(const int* cells) const;
  int area(const double* x) const;
  // Areas over the whole product of the modules' cells; throws InputError
  // when it has more than `max_states` combined states.
  AreaCounts count_areas_over_product(std::uint64_t max_states = 1u << 26) const;
  // Areas over sampled full states (rows of `states`), e.g. those visited
  // during the modules' learning passes.
  AreaCounts count_areas(const Eigen::Ref<const Eigen::MatrixXd>& states) const;

  // ---- (3) re-learning ---------------------------------------------------
  // sum_j Q_j(c_j, a) for every action (num_actions() values to `out`).
  void initial_values(const int* cells, double* out) const;
  // The value the re-learning update bootstraps from in this combined state
  // (see the header comment).
  double bootstrap_value(const int* cells) const;
  // One re-learning update with the combined reward. Does nothing and
  // returns 0 when x lies in a no-more-learning area. Returns the TD error.
  // `steps`: as QLearner::update (semi-Markov discount gamma^steps).
  double update_relearn(const double* x, int a, double r, const double* x_next, StepEnd end,
                        int steps = 1);
  // The same on cells already computed (cells() of x and of x_next), so a
  // loop that keeps the next state's cells quantises each state once.
  double update_relearn_cells(const int* cells, int a, double r, const int* next_cells, StepEnd end,
                              int steps = 1);
  // Q(lambda) traces over the re-learning area: moves the re-learned value
  // of (combined, a) by the learning rate its next update would use x
  // `amount` (alpha x delta x trace weight). A state without a row yet is
  // left alone (its first update creates it from the initial values).
  void nudge_relearn(std::uint64_t combined, int a, double amount);
  // The action the re-learning area executes greedily in these cells (its
  // row, or the initial values when unlearned; lowest index on ties).
  int relearn_greedy(const int* cells) const;
  // The re-learned values of a combined state, or nullptr when it has not
  // been updated yet.
  const double* relearn_row(std::uint64_t combined) const;
  std::int64_t num_relearn_states() const { return static_cast<std::int64_t>(row_of_.size()); }
  // The visit counts of a re-learned state's row, or nullptr.
  const std::uint32_t* relearn_visits(std::uint64_t combined) const;
  // Creates or overwrites the re-learning row of a combined state
  // (num_actions() finite values and counts), e.g. carried over from
  // another agent. Throws InputError on an index outside the combined space
  // or a non-finite value.
  void set_relearn_row(std::uint64_t combined, const double* values, const std::uint32_t* visits);
  // The combined indices of the re-learned states, in increasing order.
  std::vector<std::uint64_t> relearn_states() const;
  std::int64_t num_relearn_updates() const { return relearn_updates_; }

  // ---- (4) acting --------------------------------------------------------
  // In X_i the explorer acts on module i's row (greedy = g_i when it does not
  // explore), in X_rl on the re-learning row (initial values if unlearned).
  Decision decide(const double* x, const Explorer& explorer, std::mt19937_64& rng) const;
  Decision decide_cells(const int* cells, const Explorer& explorer, std::mt19937_64& rng) const;
  int act(const double* x, const Explorer& explorer, std::mt19937_64& rng) const {
    return decide(x, explorer, rng).action;
  }
  // Deterministic greedy policy (lowest index on ties).
  int act_greedy(const double* x) const;

  // ---- files ---------------------------------------------------------------
  // {"format": "cvarl.modular_agent", "version": 1, "options": {...},
  //  "modules": [Module...], "relearn": {"num_updates": t, "states":
  //  [combined index...], "values": [[A numbers]...], "visits": [[A]...]}}
  // with the re-learned states in increasing index order. Non-finite values
  // are refused at write and at load (InputError naming file and key).
  nlohmann::json to_json(const std::string& where = "modular agent") const;
  static ModularAgent from_json(const nlohmann::json& j,
                                const std::string& where = "modular agent");
  void save(const std::filesystem::path& path) const;
  static ModularAgent load(const std::filesystem::path& path);

 private:
  double margin(int i) const { return margins_[static_cast<size_t>(i)]; }
  // max - min of module i's rows over the cells that were learned.
  std::vector<double> learned_spreads(int i) const;
  // The re-learned row of these cells, or their initial values written to
  // `init` (num_actions() values) when the state has no row yet.
  const double* relearn_row_or_initial(const int* cells, double* init) const;
  // The row of a combined state, created with the initial values if absent.
  double* relearn_row_or_init(std::uint64_t combined, const int* cells);

  std::vector<Module> modules_;
  CoordinationOptions options_;
  AlphaTable relearn_alpha_;  // options_.relearn.alpha, looked up
  std::vector<double> margins_;
  int num_actions_ = 0;
  int min_state_dim_ = 0;
  std::uint64_t num_combined_ = 0;
  std::vector<std::uint64_t> radix_stride_;
  // Re-learning table: combined index -> row number in values_/visits_.
  std::unordered_map<std::uint64_t, std::int64_t> row_of_;
  std::vector<double> values_;
  std::vector<std::uint32_t> visits_;
  std::int64_t relearn_updates_ = 0;
};

}  // namespace cvarl::learn
