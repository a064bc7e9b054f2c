// Explorer: picks the action to execute from a Q table, mixing greedy
// actions with undirected random ones.
//
// Both rules of the brief are the same mechanism with different schedules:
//   epsilon-greedy          with probability epsilon(k) a uniformly random
//                           action, otherwise the greedy one; epsilon decays
//                           with the number k of finished episodes
//                           (EpsilonSchedule).
//   semi-uniform undirected with a fixed probability p a uniformly random
//                           action, otherwise the greedy one (the paper's
//                           real-environment rule, p = 0.2; Whitehead's and
//                           Thrun's "semi-uniform" exploration).
//   greedy                  p = 0 (evaluation).
// The random action is drawn uniformly over all num_actions actions,
// including the greedy one, so the probability of a non-greedy action is
// p (A - 1) / A.
//
// Greedy ties: with `random_ties` (default) the greedy action is drawn
// uniformly among the actions whose value equals the maximum, so a fresh
// table of zeros behaves like the paper's "robots move randomly because
// their action values are initialised to zero"; without it the lowest index
// wins (QTable::best_action).
//
// Random draws: each choose() consumes exactly one engine output for the
// explore/exploit decision, one more when exploring, and one more when a
// greedy tie has to be broken. All draws use cvarl::uniform01, so the
// same seed gives the same actions on every platform.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "cvarl/learn/q_table.h"
#include "cvarl/learn/schedule.h"

namespace cvarl::learn {

struct ExplorerOptions {
  EpsilonSchedule epsilon;  // default: fixed 0.2 (semi-uniform)
  bool random_ties = true;

  // Fixed probability p of a random action.
  static ExplorerOptions semi_uniform(double p);
  // epsilon(k) = max(epsilon_min, epsilon0 * decay^k).
  static ExplorerOptions epsilon_greedy(double epsilon0, double epsilon_min, double decay);
  // Always greedy (ties still broken by chance unless random_ties is false).
  static ExplorerOptions greedy();

  nlohmann::json to_json() const;
  static ExplorerOptions from_json(const nlohmann::json& j, const std::string& where);
};

class Explorer {
 public:
  Explorer() : Explorer(ExplorerOptions{}) {}
  explicit Explorer(ExplorerOptions options);

  // The action to execute in state s of q.
  int choose(const QTable& q, int s, std::mt19937_64& rng) const;
  // The same choice from a row of `num_actions` values.
  int choose(const double* values, int num_actions, std::mt19937_64& rng) const;
  // As choose(); `explored` tells whether the random branch was taken.
  int choose(const double* values, int num_actions, std::mt19937_64& rng, bool* explored) const;

  // The greedy choice of a row under this explorer's tie rule.
  int greedy(const double* values, int num_actions, std::mt19937_64& rng) const;

  // Advances the epsilon schedule by one episode.
  void end_episode() { ++episode_; }
  void set_episode(std::int64_t k) { episode_ = k; }
  std::int64_t episode() const { return episode_; }
  // The current exploration probability.
  double epsilon() const { return current_epsilon_(); }

  const ExplorerOptions& options() const { return options_; }

 private:
  double current_epsilon_() const { return options_.epsilon.epsilon(episode_); }

  ExplorerOptions options_;
  std::int64_t episode_ = 0;
};

}  // namespace cvarl::learn
