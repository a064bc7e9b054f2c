// QTable: the action-value function Q(s, a) of tabular Q-learning.
//
// A dense table of num_states x num_actions doubles, row-major (the values of
// one state are contiguous), all zero at construction as in step 1 of the
// paper's Q-learning algorithm (Section 4.1). States are the cell indices a
// Quantiser produces; actions are the 7 discrete motor commands.
//
//   cvarl::learn::QTable q(quantiser.num_cells());   // 7 actions
//   int a = q.best_action(s);                        // greedy
//   q.save("out/passer_task.qtable.json");
//   auto back = cvarl::learn::QTable::load("out/passer_task.qtable.json");
//
// File format (JSON, docs/learning.md):
//   {"format": "cvarl.qtable", "version": 1, "num_states": N,
//    "num_actions": A, "values": [[q(0,0), ..., q(0,A-1)], ...]}
// Every value must be a finite number: save() refuses a table holding NaN or
// infinity and load() refuses a file holding one (or a null, or a row of the
// wrong length), each with an InputError naming the file and the key.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cvarl::learn {

// The paper's 7 actions: forward and backward with left/straight/right
// steering, and stop (Section 5.1).
inline constexpr int kNumActions = 7;

class QTable {
 public:
  QTable() = default;
  // A table of zeros. Throws InputError if a size is not positive.
  explicit QTable(int num_states, int num_actions = kNumActions, double initial_value = 0.0);

  int num_states() const { return num_states_; }
  int num_actions() const { return num_actions_; }

  // Q(s, a). No bounds check in release builds; s in [0, num_states),
  // a in [0, num_actions).
  double value(int s, int a) const { return values_[index(s, a)]; }
  double& value(int s, int a) { return values_[index(s, a)]; }
  void set(int s, int a, double v) { values_[index(s, a)] = v; }

  // The num_actions values of state s, contiguous.
  const double* row(int s) const { return values_.data() + index(s, 0); }
  double* row(int s) { return values_.data() + index(s, 0); }

  // argmax_a Q(s, a). Ties go to the lowest action index, so a fresh table
  // of zeros answers 0 everywhere; use Explorer with random tie-breaking when
  // ties should be broken by chance instead.
  int best_action(int s) const;
  // max_a Q(s, a).
  double max_value(int s) const;

  // All values, row-major.
  const std::vector<double>& values() const { return values_; }

  // True when every value is finite.
  bool all_finite() const;

  // JSON form (see the file format above). to_json throws InputError naming
  // `where` and the key of the first non-finite value; from_json throws
  // InputError naming `where` and the faulty key.
  nlohmann::json to_json(const std::string& where = "Q table") const;
  static QTable from_json(const nlohmann::json& j, const std::string& where = "Q table");

  // Writes the JSON form atomically. Nothing is written when a value is not
  // finite.
  void save(const std::filesystem::path& path) const;
  static QTable load(const std::filesystem::path& path);

  friend bool operator==(const QTable&, const QTable&) = default;

 private:
  size_t index(int s, int a) const {
    return static_cast<size_t>(s) * static_cast<size_t>(num_actions_) + static_cast<size_t>(a);
  }

  int num_states_ = 0;
  int num_actions_ = 0;
  std::vector<double> values_;
};

}  // namespace cvarl::learn
