// Schedules: the learning rate alpha_t of equation (3) and the exploration
// rate epsilon of epsilon-greedy exploration.
//
// Both are small value types with a documented formula, so an experiment
// config can name them and a test can check them.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace cvarl::learn {

// The learning rate alpha_t of equation (3).
//
//   kConstant:   alpha = alpha0.
//   kVisitCount: alpha = max(alpha_min, alpha0 / (1 + n)^exponent), n = the
//                number of earlier updates of the same (s, a). With
//                exponent 1 and alpha_min 0 this is the running average of
//                the targets; an exponent in (0.5, 1] satisfies the
//                Robbins-Monro conditions (sum alpha = inf, sum alpha^2 <
//                inf), and alpha_min > 0 keeps tracking a slowly changing
//                environment (the other robot, the re-identified models).
//   kGlobalDecay: alpha = max(alpha_min, alpha0 / (1 + t / half_life)^exponent),
//                t = the number of earlier updates of the whole table.
struct LearningRateSchedule {
  enum class Kind { kConstant, kVisitCount, kGlobalDecay };
  Kind kind = Kind::kVisitCount;
  double alpha0 = 1.0;      // alpha of the first update, in (0, 1]
  double exponent = 0.8;    // w, > 0
  double alpha_min = 0.02;  // floor, in [0, alpha0]
  double half_life = 1e4;   // kGlobalDecay only: updates at which the decay starts to bite

  // alpha for an update that is the (n+1)-th of its (s, a) and the (t+1)-th
  // of the table.
  double alpha(std::uint32_t n, std::int64_t t) const;

  // Throws InputError naming `where` when a field is out of range.
  void validate(std::string_view where) const;

  nlohmann::json to_json() const;
  static LearningRateSchedule from_json(const nlohmann::json& j, const std::string& where);
};

// LearningRateSchedule::alpha with the visit-count schedule's values looked
// up instead of computed (a std::pow per update and per eligibility trace
// nudge was a few per cent of a run). The table holds alpha(n) itself for
// n = 0, 1, ... until alpha0 / (1 + n)^exponent is below alpha_min by far
// more than pow's rounding; from there alpha is alpha_min. A lookup returns
// exactly what alpha() returns (LearningRateTable.LookupEqualsTheFormula).
// Other kinds, and schedules whose floor is not reached within 65 536 visits,
// fall back to alpha().
class AlphaTable {
 public:
  AlphaTable() = default;
  explicit AlphaTable(const LearningRateSchedule& schedule);
  double operator()(std::uint32_t n, std::int64_t t) const {
    if (!floored_) return schedule_.alpha(n, t);
    return n < table_.size() ? table_[n] : schedule_.alpha_min;
  }

 private:
  LearningRateSchedule schedule_;
  std::vector<double> table_;
  bool floored_ = false;  // kVisitCount with its floor reached inside the table
};

// The exploration probability of an Explorer as a function of the number of
// finished episodes k:
//   epsilon(k) = max(epsilon_min, epsilon0 * decay^k).
// decay = 1 gives a fixed probability (the semi-uniform rule of the paper:
// epsilon0 = epsilon_min = 0.2).
struct EpsilonSchedule {
  double epsilon0 = 0.2;     // in [0, 1]
  double epsilon_min = 0.2;  // in [0, epsilon0]
  double decay = 1.0;        // per episode, in (0, 1]

  double epsilon(std::int64_t episode) const;
  void validate(std::string_view where) const;

  nlohmann::json to_json() const;
  static EpsilonSchedule from_json(const nlohmann::json& j, const std::string& where);
};

}  // namespace cvarl::learn
