#include "cvarl/learn/modular_learner.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "cvarl/core/error.h"
#include "cvarl/learn/value_transfer.h"

namespace cvarl::learn {

namespace {

std::vector<int> cells_of(const Module& m, const Eigen::MatrixXd& states) {
  std::vector<int> out(static_cast<size_t>(states.rows()));
  Eigen::VectorXd row;
  for (Eigen::Index r = 0; r < states.rows(); ++r) {
    row = states.row(r).transpose();
    out[static_cast<size_t>(r)] = m.quantiser.cell(row.data(), m.dims.data());
  }
  return out;
}

}  // namespace

ModularLearner::ModularLearner(ModularAgent agent, double lambda, double relearn_lambda,
                               bool margin_relative)
    : agent_(std::move(agent)),
      margin_relative_(margin_relative),
      lambda_(lambda),
      traces_(static_cast<size_t>(agent_.num_modules()), EligibilityTraces(lambda)),
      relearn_traces_(relearn_lambda) {}

int ModularLearner::act(const double* x, const Explorer& explorer, std::mt19937_64& rng) const {
  if (!coordinated_) return agent_.act_module(0, x, explorer, rng);
  return agent_.act(x, explorer, rng);
}

void ModularLearner::learn(const double* x, int a, std::span<const double> rewards,
                           const double* x_next, StepEnd end, int steps) {
  if (static_cast<int>(rewards.size()) != agent_.num_modules()) {
    throw std::invalid_argument("modular learner: " + std::to_string(rewards.size()) +
                                " rewards for " + std::to_string(agent_.num_modules()) +
                                " modules");
  }
  if (!coordinated_) {
    learn_modules(x, a, rewards, x_next, end, steps);
    return;
  }
  double total = rewards[0];
  for (size_t i = 1; i < rewards.size(); ++i) total += rewards[i];
  relearn(x, a, total, x_next, end, steps);
  // After the re-learning update, whose areas are those the action was
  // chosen in.
  if (modules_learn_) learn_modules(x, a, rewards, x_next, end, steps);
}

void ModularLearner::learn_modules(const double* x, int a, std::span<const double> rewards,
                                   const double* x_next, StepEnd end, int steps) {
  for (int i = 0; i < agent_.num_modules(); ++i) {
    update_module(i, x, a, rewards[static_cast<size_t>(i)], x_next, end, steps);
  }
}

// Module i by equation (3) with its own reward, and its traces.
void ModularLearner::update_module(int i, const double* x, int a, double reward,
                                   const double* x_next, StepEnd end, int steps) {
  Module& m = agent_.module(i);
  const int cell = m.cell(x);
  const bool greedy = m.q.best_action(cell) == a;  // before the update
  const double delta = agent_.update_module(i, x, a, reward, x_next, end, steps);
  traces_[static_cast<size_t>(i)].propagate_with(
      cell, a, std::pow(m.learner.options().gamma * lambda_, steps), greedy,
      [&](std::int64_t tc, int ta, double w) {
        const int c = static_cast<int>(tc);
        m.nudge(c, ta, m.learner.next_alpha(c, ta) * delta * w);
      });
}

// The re-learning area's update, and its traces.
void ModularLearner::relearn(const double* x, int a, double reward, const double* x_next,
                             StepEnd end, int steps) {
  int c[ModularAgent::kMaxModules], c2[ModularAgent::kMaxModules];
  agent_.cells(x, c);
  if (agent_.area_of_cells(c) != kRelearnArea) {
    // A no-more-learning area: nothing learns here, and the re-learned
    // decisions before it bootstrapped from its fixed values.
    relearn_traces_.clear();
    return;
  }
  const bool greedy = agent_.relearn_greedy(c) == a;  // before the update
  if (end == StepEnd::kTerminated) {
    std::copy(c, c + agent_.num_modules(), c2);
  } else {
    agent_.cells(x_next, c2);
  }
  const double delta = agent_.update_relearn_cells(c, a, reward, c2, end, steps);
  relearn_traces_.propagate_with(
      static_cast<std::int64_t>(agent_.combined_index(c)), a,
      std::pow(agent_.options().relearn.gamma * relearn_traces_.lambda(), steps), greedy,
      [&](std::int64_t idx, int ta, double w) {
        agent_.nudge_relearn(static_cast<std::uint64_t>(idx), ta, delta * w);
      });
}

std::uint64_t ModularLearner::key(const double* x) const {
  int c[ModularAgent::kMaxModules];
  agent_.cells(x, c);
  return agent_.combined_index(c);
}

void ModularLearner::end_trial() {
  for (auto& t : traces_) t.clear();
  relearn_traces_.clear();
}

void ModularLearner::coordinate() {
  if (margin_relative_) {
    std::vector<double> m;
    for (int i = 0; i < agent_.num_modules(); ++i) {
      m.push_back(agent_.options().margin * agent_.mean_spread(i));
    }
    agent_.set_margins(m);
  }
  coordinated_ = true;
}

void ModularLearner::keep_modules_learning() {
  modules_learn_ = true;
  for (int i = 0; i < agent_.num_modules(); ++i) {
    QLearner& l = agent_.module(i).learner;
    l.raise_visits(floor_visits(l.options().alpha));
  }
}

std::uint32_t ModularLearner::floor_visits(const LearningRateSchedule& alpha) {
  std::uint32_t n = 1;
  while (n < (1u << 30) && alpha.alpha(n, 0) > alpha.alpha_min) n *= 2;
  return n;
}

void ModularLearner::transfer_to(ModularLearner& to, const Eigen::MatrixXd& old_states,
                                 const Eigen::MatrixXd& new_states) const {
  if (to.num_modules() != num_modules()) {
    throw std::invalid_argument("modular learner: transfer from " + std::to_string(num_modules()) +
                                " to " + std::to_string(to.num_modules()) + " modules");
  }
  for (int i = 0; i < agent_.num_modules(); ++i) {
    const Module& old_m = agent_.module(i);
    Module& new_m = to.agent_.module(i);
    new_m.q = transfer_values(old_m.q, cells_of(old_m, old_states), cells_of(new_m, new_states),
                              new_m.quantiser.num_cells());
  }
  to.coordinated_ = coordinated_;
  if (!agent_.options().module_margins.empty()) {
    to.agent_.set_margins(agent_.options().module_margins);  // relative margins, as fixed
  }
  to.margin_relative_ = margin_relative_;
  transfer_relearn_rows(old_states, new_states, to.agent_);
}

void ModularLearner::transfer_relearn_rows(const Eigen::MatrixXd& old_states,
                                           const Eigen::MatrixXd& new_states,
                                           ModularAgent& to) const {
  if (agent_.num_relearn_states() == 0) return;
  // new combined -> (old combined -> samples)
  std::map<std::uint64_t, std::map<std::uint64_t, int>> sources;
  int c[ModularAgent::kMaxModules];
  Eigen::VectorXd row;
  for (Eigen::Index t = 0; t < old_states.rows() && t < new_states.rows(); ++t) {
    row = old_states.row(t).transpose();
    agent_.cells(row.data(), c);
    const std::uint64_t old_idx = agent_.combined_index(c);
    if (agent_.relearn_row(old_idx) == nullptr) continue;
    row = new_states.row(t).transpose();
    to.cells(row.data(), c);
    sources[to.combined_index(c)][old_idx] += 1;
  }
  for (const auto& [new_idx, olds] : sources) {
    std::uint64_t o = olds.begin()->first;
    int most = 0;
    for (const auto& [idx, count] : olds) {
      if (count > most) {
        most = count;
        o = idx;
      }
    }
    to.set_relearn_row(new_idx, agent_.relearn_row(o), agent_.relearn_visits(o));
  }
}

nlohmann::json ModularLearner::to_json() const {
  nlohmann::json j = agent_.to_json();
  j["coordinated"] = coordinated_;
  if (lambda_ > 0) j["lambda"] = lambda_;
  if (margin_relative_) j["margin_relative"] = true;
  if (relearn_traces_.lambda() > 0) j["relearn_lambda"] = relearn_traces_.lambda();
  if (modules_learn_) j["modules_learn"] = true;
  return j;
}

ModularLearner ModularLearner::from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": expected an object");
  nlohmann::json doc = j;
  // An optional number in [0, 1] (0 when absent), taken out of `doc`.
  auto take_lambda = [&doc, &where](const char* key) {
    if (!doc.contains(key)) return 0.0;
    const nlohmann::json& v = doc[key];
    if (!v.is_number() || !(v.get<double>() >= 0.0) || !(v.get<double>() <= 1.0)) {
      throw InputError(where + ": key '" + key + "': expected a number in [0, 1]");
    }
    const double out = v.get<double>();
    doc.erase(key);
    return out;
  };
  // An optional true / false (false when absent), taken out of `doc`.
  auto take_bool = [&doc, &where](const char* key) {
    if (!doc.contains(key)) return false;
    if (!doc[key].is_boolean()) {
      throw InputError(where + ": key '" + key + "': expected true or false");
    }
    const bool out = doc[key].get<bool>();
    doc.erase(key);
    return out;
  };
  const double lambda = take_lambda("lambda");
  if (!doc.contains("coordinated") || !doc["coordinated"].is_boolean()) {
    throw InputError(where + ": key 'coordinated': expected true or false");
  }
  const bool relative = take_bool("margin_relative");
  const double relearn_lambda = take_lambda("relearn_lambda");
  const bool modules_learn = take_bool("modules_learn");
  ModularLearner out(ModularAgent::from_json(doc), lambda, relearn_lambda, relative);
  out.coordinated_ = doc["coordinated"].get<bool>();
  out.modules_learn_ = modules_learn;
  return out;
}

std::string ModularLearner::describe() const {
  std::string cells;
  for (int i = 0; i < agent_.num_modules(); ++i) {
    if (i > 0) cells += " x ";
    cells += std::to_string(agent_.module(i).quantiser.num_cells());
  }
  return "modular: " + cells + " cells, " + std::to_string(agent_.num_relearn_states()) +
         " re-learning states";
}

}  // namespace cvarl::learn
