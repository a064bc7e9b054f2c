// Adapters from learn/'s agents to the protocol's Agent interface.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "cvarl/core/error.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/learn/eligibility_traces.h"
#include "cvarl/learn/modular_learner.h"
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

// One state entry a module reads, and the visibility entry of its target
// (-1: none, or the entry is itself the visibility).
struct Axis {
  int dim = 0;
  int vis = -1;
};

bool in_view(const Eigen::MatrixXd& samples, Eigen::Index r, int vis) {
  return vis < 0 || samples(r, vis) > 0.5;
}

// Lag-1 autocorrelation of column `col` over consecutive rows with the
// target in view at both (replayed trials are back to back; the few pairs
// that straddle two trials do not matter).
double lag1_autocorrelation(const Eigen::MatrixXd& samples, int col, int vis) {
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (Eigen::Index r = 1; r < samples.rows(); ++r) {
    if (!in_view(samples, r, vis) || !in_view(samples, r - 1, vis)) continue;
    const double x = samples(r - 1, col), y = samples(r, col);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    syy += y * y;
    sxy += x * y;
  }
  if (n < 3) return 1.0;
  const double cov = sxy / n - (sx / n) * (sy / n);
  const double vx = sxx / n - (sx / n) * (sx / n), vy = syy / n - (sy / n) * (sy / n);
  return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : 1.0;
}

// The entries a module over `targets` reads: per target its leading
// continuous entries while their lag-1 autocorrelation is at least
// cfg.min_autocorrelation (at least one; for the goal at most
// cfg.goal_axes, none and no visibility when that is -1), then its
// visibility entry.
std::vector<Axis> module_axes(const std::vector<Segment>& segs,
                              const std::set<std::string>& targets, const Eigen::MatrixXd& samples,
                              const LearnConfig& cfg) {
  std::vector<Axis> out;
  for (const auto& s : segs) {
    if (!targets.count(s.target)) continue;
    const int cap = s.target == "goal" ? cfg.goal_axes : s.size;
    if (cap < 0) continue;
    int kept = 0;
    for (int k = 0; k < s.size && kept < cap; ++k) {
      const int d = s.offset + k;
      if (d == s.visibility) continue;
      if (kept > 0 && lag1_autocorrelation(samples, d, s.visibility) < cfg.min_autocorrelation)
        break;
      out.push_back({d, s.visibility});
      ++kept;
    }
    if (s.visibility >= 0) out.push_back({s.visibility, -1});
  }
  return out;
}

std::vector<int> dims_of(const std::vector<Axis>& axes) {
  std::vector<int> d;
  for (const auto& a : axes) d.push_back(a.dim);
  return d;
}

// Column `dim` of `samples` over the rows where its target (visibility
// entry `vis`, -1: none) is in view.
std::vector<double> in_view_column(const Eigen::MatrixXd& samples, int dim, int vis) {
  std::vector<double> col;
  for (Eigen::Index r = 0; r < samples.rows(); ++r) {
    if (in_view(samples, r, vis)) col.push_back(samples(r, dim));
  }
  return col;
}

// The edges of `bins` equal-frequency bins over `col`.
std::vector<double> equal_frequency_edges(const std::vector<double>& col, int bins) {
  learn::QuantiserOptions o;
  o.method = learn::QuantiserOptions::Method::kEqualFrequency;
  o.bins_per_axis = {bins};
  Eigen::Map<const Eigen::MatrixXd> m(col.data(), static_cast<Eigen::Index>(col.size()), 1);
  return learn::Quantiser::fit(m, o).edges(0);
}

// Equal-frequency bins per entry: two for 0/1 entries (visibility),
// cfg.bins for the others, with the quantiles taken over the rows where the
// entry's target is in view (out of view, an estimator runs on its own
// prediction, and those rows would pull the edges away from what the robot
// sees). Coarsened from the last entry backwards while the grid is too big.
learn::Quantiser fit_quantiser(const Eigen::MatrixXd& samples, const std::vector<Axis>& axes,
                               const LearnConfig& cfg) {
  std::vector<int> bins;
  for (const auto& a : axes) {
    bins.push_back(is_binary(samples, a.dim) ? 2 : cfg.bins);
  }
  auto cells = [&] {
    double c = 1;
    for (int b : bins) c *= b;
    return c;
  };
  for (int j = static_cast<int>(bins.size()) - 1; j >= 0 && cells() > kMaxCells; --j) {
    if (bins[static_cast<size_t>(j)] > 2) bins[static_cast<size_t>(j)] = 2;
  }
  while (cells() > kMaxCells && bins.size() > 1) bins.pop_back();
  std::vector<std::vector<double>> edges;
  for (size_t j = 0; j < bins.size(); ++j) {
    const Axis& a = axes[j];
    if (is_binary(samples, a.dim)) {  // 0/1: one edge between them, whatever the shares
      edges.push_back({0.5});
      continue;
    }
    std::vector<double> col = in_view_column(samples, a.dim, a.vis);
    if (col.size() < static_cast<size_t>(4 * bins[j])) {  // hardly ever seen: all rows
      col.assign(samples.col(a.dim).data(), samples.col(a.dim).data() + samples.rows());
    }
    edges.push_back(equal_frequency_edges(col, bins[j]));
  }
  return learn::Quantiser::from_edges(static_cast<int>(axes.size()), edges);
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

// The paper's agent for one robot: a task module and a collision module, as
// a learn::ModularLearner whose module 0 learns the task reward and module 1
// the collision reward.
class ModularAdapter final : public Agent {
 public:
  ModularAdapter(const std::vector<Segment>& segs, world::Role role, const Eigen::MatrixXd& samples,
                 const LearnConfig& cfg)
      : role_(role) {
    std::set<std::string> task_targets = {"ball"}, others;
    for (const auto& s : segs) {
      if (s.target != "ball" && s.target != "goal") others.insert(s.target);
    }
    if (role == world::Role::Shooter) {
      task_targets.insert("goal");
    } else {
      task_targets.insert(others.begin(), others.end());
    }
    std::vector<Axis> task = module_axes(segs, task_targets, samples, cfg);
    std::vector<Axis> coll = module_axes(segs, others, samples, cfg);
    if (coll.empty()) coll = task;
    std::vector<learn::Module> modules;
    auto lo = learner_options(cfg);
    modules.push_back(learn::Module::make(role == world::Role::Shooter ? "shoot" : "pass",
                                          dims_of(task), fit_quantiser(samples, task, cfg), lo));
    modules.push_back(
        learn::Module::make("avoid", dims_of(coll), fit_quantiser(samples, coll, cfg), lo));
    learn::CoordinationOptions co;
    co.relearn = lo;
    co.margin = cfg.margin;
    learner_ = learn::ModularLearner(learn::ModularAgent(std::move(modules), co), cfg.lambda,
                                     cfg.relearn_lambda, cfg.margin_relative);
  }
  ModularAdapter(learn::ModularLearner learner, world::Role role)
      : learner_(std::move(learner)), role_(role) {}

  int act(const Eigen::VectorXd& s, std::mt19937_64& rng, double explore) override {
    learn::Explorer ex(explorer_options(explore));
    return learner_.act(s.data(), ex, rng);
  }

  void learn(const Eigen::VectorXd& s, int a, const StepReward& r, const Eigen::VectorXd& s2,
             bool terminal, int steps) override {
    const double rewards[] = {r.task, r.collision};  // the modules' order
    learner_.learn(s.data(), a, rewards, s2.data(),
                   terminal ? learn::StepEnd::kTerminated : learn::StepEnd::kContinue, steps);
  }

  void keep_modules_learning() override { learner_.keep_modules_learning(); }
  std::unique_ptr<Agent> clone() const override { return std::make_unique<ModularAdapter>(*this); }
  std::uint64_t key(const Eigen::VectorXd& s) const override { return learner_.key(s.data()); }
  void end_trial() override { learner_.end_trial(); }
  void coordinate() override { learner_.coordinate(); }

  std::unique_ptr<Agent> transfer(const std::vector<Segment>& segs,
                                  const Eigen::MatrixXd& old_states,
                                  const Eigen::MatrixXd& new_states,
                                  const LearnConfig& cfg) const override {
    auto out = std::make_unique<ModularAdapter>(segs, role_, new_states, cfg);  // cfg's lambda
    learner_.transfer_to(out->learner_, old_states, new_states);
    return out;
  }

  nlohmann::json to_json() const override { return learner_.to_json(); }
  std::string describe() const override { return learner_.describe(); }

 private:
  learn::ModularLearner learner_;
  world::Role role_ = world::Role::Shooter;
};

class TabularAdapter final : public Agent {
 public:
  TabularAdapter(const std::vector<Segment>& segs, const Eigen::MatrixXd& samples,
                 const LearnConfig& cfg) {
    std::vector<Axis> axes;
    for (const auto& s : segs) {
      for (int k = 0; k < s.size; ++k) {
        const int d = s.offset + k;
        axes.push_back({d, d == s.visibility ? -1 : s.visibility});
      }
    }
    agent_ = learn::TabularAgent(fit_quantiser(samples, axes, cfg), learner_options(cfg));
    set_traces(cfg);
  }
  explicit TabularAdapter(learn::TabularAgent agent) : agent_(std::move(agent)) {}
  int act(const Eigen::VectorXd& s, std::mt19937_64& rng, double explore) override {
    learn::Explorer ex(explorer_options(explore));
    return agent_.act(s.data(), ex, rng);
  }
  void learn(const Eigen::VectorXd& s, int a, const StepReward& r, const Eigen::VectorXd& s2,
             bool terminal, int steps) override {
    const int cell = agent_.state(s.data());
    const bool greedy = agent_.q().best_action(cell) == a;  // before the update
    const double delta =
        agent_.update(s.data(), a, r.total(), s2.data(),
                      terminal ? learn::StepEnd::kTerminated : learn::StepEnd::kContinue, steps);
    traces_.propagate(agent_.q(), agent_.learner(), cell, a, delta,
                      std::pow(gamma_ * traces_.lambda(), steps), greedy);
  }
  void end_trial() override { traces_.clear(); }
  double gamma() const { return agent_.learner().options().gamma; }
  void set_traces(const LearnConfig& cfg) { set_traces(cfg.gamma, cfg.lambda); }
  void set_traces(double gamma, double lambda) {
    gamma_ = gamma;
    traces_ = learn::EligibilityTraces(lambda);
  }
  std::uint64_t key(const Eigen::VectorXd& s) const override {
    return static_cast<std::uint64_t>(agent_.state(s.data()));
  }
  nlohmann::json to_json() const override {
    nlohmann::json j = agent_.to_json();
    if (traces_.lambda() > 0) j["lambda"] = traces_.lambda();
    return j;
  }
  std::string describe() const override {
    return fmt::format("tabular: {} cells", agent_.quantiser().num_cells());
  }
  std::unique_ptr<Agent> transfer(const std::vector<Segment>& segs,
                                  const Eigen::MatrixXd& old_states,
                                  const Eigen::MatrixXd& new_states,
                                  const LearnConfig& cfg) const override {
    auto out = std::make_unique<TabularAdapter>(segs, new_states, cfg);
    std::vector<int> old_dims, new_dims;
    for (int k = 0; k < agent_.quantiser().input_dim(); ++k) old_dims.push_back(k);
    for (int k = 0; k < out->agent_.quantiser().input_dim(); ++k) new_dims.push_back(k);
    out->agent_.q() =
        learn::transfer_values(agent_.q(), cells_of(agent_.quantiser(), old_dims, old_states),
                               cells_of(out->agent_.quantiser(), new_dims, new_states),
                               out->agent_.quantiser().num_cells());
    return out;
  }

  std::unique_ptr<Agent> clone() const override { return std::make_unique<TabularAdapter>(*this); }

 private:
  learn::TabularAgent agent_;
  double gamma_ = 0.99;
  learn::EligibilityTraces traces_;
};

}  // namespace

std::unique_ptr<Agent> make_modular_agent(const std::vector<Segment>& segments, world::Role role,
                                          const Eigen::MatrixXd& samples, const LearnConfig& cfg) {
  return std::make_unique<ModularAdapter>(segments, role, samples, cfg);
}

std::unique_ptr<Agent> load_agent(const nlohmann::json& j, world::Role role) {
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string()) {
    throw InputError("agent: expected an object with a string key 'format'");
  }
  if (j["format"] == "cvarl.modular_agent") {
    return std::make_unique<ModularAdapter>(learn::ModularLearner::from_json(j), role);
  }
  nlohmann::json doc = j;
  // An optional number in [0, 1] (0 when absent), taken out of `doc`.
  auto take_lambda = [&doc](const char* key) {
    if (!doc.contains(key)) return 0.0;
    const nlohmann::json& v = doc[key];
    if (!v.is_number() || !(v.get<double>() >= 0.0) || !(v.get<double>() <= 1.0)) {
      throw InputError(std::string("agent: key '") + key + "': expected a number in [0, 1]");
    }
    const double out = v.get<double>();
    doc.erase(key);
    return out;
  };
  const double lambda = take_lambda("lambda");
  auto a = std::make_unique<TabularAdapter>(learn::TabularAgent::from_json(doc));
  a->set_traces(a->gamma(), lambda);
  return a;
}

std::unique_ptr<Agent> make_tabular_agent(const std::vector<Segment>& segments,
                                          const Eigen::MatrixXd& samples, const LearnConfig& cfg) {
  return std::make_unique<TabularAdapter>(segments, samples, cfg);
}

}  // namespace cvarl::experiment
