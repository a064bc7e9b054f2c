// Adapters from learn/'s agents to the protocol's Agent interface.
#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "cvarl/core/error.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/learn/json_util.h"
#include "cvarl/learn/modular_agent.h"
#include "cvarl/learn/tabular_agent.h"
#include "cvarl/learn/value_transfer.h"

namespace cvarl::experiment {

namespace {

// Grids larger than this are coarsened (later axes first) so a table stays
// learnable in the trial budget.
constexpr double kMaxCells = 60000;

learn::QLearnerOptions learner_options(const LearnConfig& cfg) {
  learn::QLearnerOptions o;
  o.gamma = cfg.gamma;
  o.alpha.kind = learn::LearningRateSchedule::Kind::kVisitCount;
  o.alpha.alpha0 = 1.0;
  o.alpha.exponent = cfg.alpha_power;
  o.alpha.alpha_min = cfg.alpha_min;
  return o;
}

bool is_binary(const Eigen::MatrixXd& samples, int col) {
  for (Eigen::Index r = 0; r < samples.rows(); ++r) {
    double v = samples(r, col);
    if (v != 0.0 && v != 1.0) return false;
  }
  return true;
}

// Equal-frequency bins per dimension: two for 0/1 entries (visibility),
// cfg.bins for the others, coarsened from the last dimension backwards while
// the grid is too big.
learn::Quantiser fit_quantiser(const Eigen::MatrixXd& samples, const std::vector<int>& dims,
                               const LearnConfig& cfg) {
  Eigen::MatrixXd part = learn::gather_columns(samples, dims);
  learn::QuantiserOptions o;
  o.method = learn::QuantiserOptions::Method::kEqualFrequency;
  for (size_t j = 0; j < dims.size(); ++j) {
    o.bins_per_axis.push_back(is_binary(samples, dims[j]) ? 2 : cfg.bins);
  }
  auto cells = [&] {
    double c = 1;
    for (int b : o.bins_per_axis) c *= b;
    return c;
  };
  for (int j = static_cast<int>(o.bins_per_axis.size()) - 1; j >= 0 && cells() > kMaxCells; --j) {
    if (o.bins_per_axis[static_cast<size_t>(j)] > 2) o.bins_per_axis[static_cast<size_t>(j)] = 2;
  }
  while (cells() > kMaxCells && o.bins_per_axis.size() > 1) o.bins_per_axis.pop_back();
  o.num_axes = static_cast<int>(o.bins_per_axis.size());
  return learn::Quantiser::fit(part, o);
}

std::vector<int> dims_of(const std::vector<Segment>& segs, const std::set<std::string>& targets) {
  std::vector<int> d;
  for (const auto& s : segs) {
    if (!targets.count(s.target)) continue;
    for (int k = 0; k < s.size; ++k) d.push_back(s.offset + k);
  }
  return d;
}

learn::ExplorerOptions explorer_options(double explore) {
  return explore > 0 ? learn::ExplorerOptions::semi_uniform(explore)
                     : learn::ExplorerOptions::greedy();
}

std::vector<int> cells_of(const learn::Quantiser& qz, const std::vector<int>& dims,
                          const Eigen::MatrixXd& states) {
  std::vector<int> out(static_cast<size_t>(states.rows()));
  Eigen::VectorXd row;
  for (Eigen::Index r = 0; r < states.rows(); ++r) {
    row = states.row(r).transpose();
    out[static_cast<size_t>(r)] = qz.cell(row.data(), dims.data());
  }
  return out;
}

class ModularAdapter final : public Agent {
 public:
  ModularAdapter(const std::vector<Segment>& segs, world::Role role, const Eigen::MatrixXd& samples,
                 const LearnConfig& cfg) {
    std::set<std::string> task_targets = {"ball"}, others;
    for (const auto& s : segs) {
      if (s.target != "ball" && s.target != "goal") others.insert(s.target);
    }
    if (role == world::Role::Shooter) {
      task_targets.insert("goal");
    } else {
      task_targets.insert(others.begin(), others.end());
    }
    std::vector<int> task_dims = dims_of(segs, task_targets);
    std::vector<int> coll_dims = dims_of(segs, others);
    if (coll_dims.empty()) coll_dims = task_dims;
    std::vector<learn::Module> modules;
    auto lo = learner_options(cfg);
    modules.push_back(learn::Module::make(role == world::Role::Shooter ? "shoot" : "pass", task_dims,
                                          fit_quantiser(samples, task_dims, cfg), lo));
    modules.push_back(
        learn::Module::make("avoid", coll_dims, fit_quantiser(samples, coll_dims, cfg), lo));
    learn::CoordinationOptions co;
    co.relearn = lo;
    agent_ = learn::ModularAgent(std::move(modules), co);
    role_ = role;
  }

  // The agent of a to_json() document (a checkpoint), acting as `role`.
  ModularAdapter(const nlohmann::json& j, world::Role role)
      : agent_(learn::ModularAgent::from_json(j, "modular agent")), role_(role) {
    const nlohmann::json& c = learn::member(j, "modular agent", "coordinated");
    if (!c.is_boolean()) throw InputError("modular agent: key 'coordinated': expected true or false");
    coordinated_ = c.get<bool>();
  }

  int act(const Eigen::VectorXd& s, std::mt19937_64& rng, double explore) override {
    learn::Explorer ex(explorer_options(explore));
    if (!coordinated_) return agent_.act_module(0, s.data(), ex, rng);
    return agent_.act(s.data(), ex, rng);
  }

  void learn(const Eigen::VectorXd& s, int a, const StepReward& r, const Eigen::VectorXd& s2,
             bool terminal, int steps) override {
    auto end = terminal ? learn::StepEnd::kTerminated : learn::StepEnd::kContinue;
    if (!coordinated_) {
      agent_.update_module(0, s.data(), a, r.task, s2.data(), end, steps);
      agent_.update_module(1, s.data(), a, r.collision, s2.data(), end, steps);
    } else {
      agent_.update_relearn(s.data(), a, r.total(), s2.data(), end, steps);
    }
  }

  std::uint64_t key(const Eigen::VectorXd& s) const override {
    int c[learn::ModularAgent::kMaxModules];
    agent_.cells(s.data(), c);
    return agent_.combined_index(c);
  }

  void coordinate() override { coordinated_ = true; }

  std::unique_ptr<Agent> transfer(const std::vector<Segment>& segs, const Eigen::MatrixXd& old_states,
                                  const Eigen::MatrixXd& new_states,
                                  const LearnConfig& cfg) const override {
    auto out = std::make_unique<ModularAdapter>(segs, role_, new_states, cfg);
    for (int i = 0; i < agent_.num_modules(); ++i) {
      const learn::Module& old_m = agent_.module(i);
      learn::Module& new_m = out->agent_.module(i);
      new_m.q = learn::transfer_values(old_m.q, cells_of(old_m.quantiser, old_m.dims, old_states),
                                       cells_of(new_m.quantiser, new_m.dims, new_states),
                                       new_m.quantiser.num_cells());
    }
    out->coordinated_ = coordinated_;
    return out;
  }

  nlohmann::json to_json() const override {
    nlohmann::json j = agent_.to_json();
    j["coordinated"] = coordinated_;
    return j;
  }

  std::string describe() const override {
    return fmt::format("modular: {} x {} cells, {} re-learning states",
                       agent_.module(0).quantiser.num_cells(),
                       agent_.module(1).quantiser.num_cells(), agent_.num_relearn_states());
  }

 private:
  learn::ModularAgent agent_;
  world::Role role_ = world::Role::Shooter;
  bool coordinated_ = false;
};

class TabularAdapter final : public Agent {
 public:
  TabularAdapter(const std::vector<Segment>& segs, const Eigen::MatrixXd& samples,
                 const LearnConfig& cfg) {
    std::vector<int> dims;
    for (const auto& s : segs) {
      for (int k = 0; k < s.size; ++k) dims.push_back(s.offset + k);
    }
    agent_ = learn::TabularAgent(fit_quantiser(samples, dims, cfg), learner_options(cfg));
  }
  // The agent of a to_json() document (a checkpoint).
  explicit TabularAdapter(const nlohmann::json& j)
      : agent_(learn::TabularAgent::from_json(j, "tabular agent")) {}
  int act(const Eigen::VectorXd& s, std::mt19937_64& rng, double explore) override {
    learn::Explorer ex(explorer_options(explore));
    return agent_.act(s.data(), ex, rng);
  }
  void learn(const Eigen::VectorXd& s, int a, const StepReward& r, const Eigen::VectorXd& s2,
             bool terminal, int steps) override {
    agent_.update(s.data(), a, r.total(), s2.data(),
                  terminal ? learn::StepEnd::kTerminated : learn::StepEnd::kContinue, steps);
  }
  std::uint64_t key(const Eigen::VectorXd& s) const override {
    return static_cast<std::uint64_t>(agent_.state(s.data()));
  }
  nlohmann::json to_json() const override { return agent_.to_json(); }
  std::string describe() const override {
    return fmt::format("tabular: {} cells", agent_.quantiser().num_cells());
  }
  std::unique_ptr<Agent> transfer(const std::vector<Segment>& segs, const Eigen::MatrixXd& old_states,
                                  const Eigen::MatrixXd& new_states,
                                  const LearnConfig& cfg) const override {
    auto out = std::make_unique<TabularAdapter>(segs, new_states, cfg);
    std::vector<int> old_dims, new_dims;
    for (int k = 0; k < agent_.quantiser().input_dim(); ++k) old_dims.push_back(k);
    for (int k = 0; k < out->agent_.quantiser().input_dim(); ++k) new_dims.push_back(k);
    out->agent_.q() = learn::transfer_values(
        agent_.q(), cells_of(agent_.quantiser(), old_dims, old_states),
        cells_of(out->agent_.quantiser(), new_dims, new_states), out->agent_.quantiser().num_cells());
    return out;
  }

 private:
  learn::TabularAgent agent_;
};

}  // namespace

std::unique_ptr<Agent> make_modular_agent(const std::vector<Segment>& segments, world::Role role,
                                          const Eigen::MatrixXd& samples, const LearnConfig& cfg) {
  return std::make_unique<ModularAdapter>(segments, role, samples, cfg);
}

std::unique_ptr<Agent> make_tabular_agent(const std::vector<Segment>& segments,
                                          const Eigen::MatrixXd& samples, const LearnConfig& cfg) {
  return std::make_unique<TabularAdapter>(segments, samples, cfg);
}

std::unique_ptr<Agent> load_agent(const nlohmann::json& j, world::Role role) {
  if (j.is_object() && j.contains("format") && j["format"] == "cvarl.tabular_agent") {
    return std::make_unique<TabularAdapter>(j);
  }
  return std::make_unique<ModularAdapter>(j, role);
}

}  // namespace cvarl::experiment
