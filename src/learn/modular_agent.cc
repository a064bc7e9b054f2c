#include "cvarl/learn/modular_agent.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/core/printable.h"

namespace cvarl::learn {

namespace {

constexpr const char* kFormat = "cvarl.modular_agent";
constexpr int kVersion = 1;
constexpr int kMaxActions = 64;

struct RowStats {
  int greedy = 0;
  double max = 0.0;
  double min = 0.0;
};

RowStats stats_of(const double* q, int n) {
  RowStats s{0, q[0], q[0]};
  for (int a = 1; a < n; ++a) {
    if (q[a] > s.max) {
      s.max = q[a];
      s.greedy = a;
    }
    s.min = std::min(s.min, q[a]);
  }
  return s;
}

}  // namespace

nlohmann::json CoordinationOptions::to_json() const {
  return {{"margin", margin}, {"module_margins", module_margins}, {"relearn", relearn.to_json()}};
}

CoordinationOptions CoordinationOptions::from_json(const nlohmann::json& j,
                                                   const std::string& where) {
  CoordinationOptions o;
  o.margin = finite_number(member(j, where, "margin"), where, "margin");
  o.module_margins = finite_vector(member(j, where, "module_margins"), where, "module_margins");
  o.relearn = QLearnerOptions::from_json(member(j, where, "relearn"), where + ": relearn");
  return o;
}

ModularAgent::ModularAgent(std::vector<Module> modules, CoordinationOptions options)
    : modules_(std::move(modules)), options_(std::move(options)) {
  const std::string where = "modular agent";
  if (modules_.empty() || static_cast<int>(modules_.size()) > kMaxModules) {
    throw InputError(where + ": key 'modules': need 1 to " + std::to_string(kMaxModules) +
                     " modules, got " + std::to_string(modules_.size()));
  }
  num_actions_ = modules_[0].q.num_actions();
  if (num_actions_ > kMaxActions) throw InputError(where + ": too many actions");
  for (const Module& m : modules_) {
    if (m.q.num_actions() != num_actions_) {
      throw InputError(where + ": module '" + printable(m.name) + "' has " +
                       std::to_string(m.q.num_actions()) + " actions, expected " +
                       std::to_string(num_actions_));
    }
    if (m.q.num_states() != m.quantiser.num_cells()) {
      throw InputError(where + ": module '" + printable(m.name) +
                       "': Q table and quantiser sizes differ");
    }
    min_state_dim_ = std::max(min_state_dim_, m.max_dim() + 1);
  }
  if (!options_.module_margins.empty() && options_.module_margins.size() != modules_.size()) {
    throw InputError(where + ": key 'module_margins': expected one margin per module");
  }
  margins_ = options_.module_margins.empty() ? std::vector<double>(modules_.size(), options_.margin)
                                             : options_.module_margins;
  for (double m : margins_) {
    if (!(m >= 0.0) || !std::isfinite(m)) {
      throw InputError(where + ": key 'margin': margins must be finite and >= 0");
    }
  }
  options_.relearn.validate(where + ": relearn");
  std::uint64_t stride = 1;
  for (const Module& m : modules_) {
    radix_stride_.push_back(stride);
    std::uint64_t n = static_cast<std::uint64_t>(m.quantiser.num_cells());
    if (stride > (std::uint64_t{1} << 62) / n) {
      throw InputError(where + ": the combined state space is larger than 2^62");
    }
    stride *= n;
  }
  num_combined_ = stride;
  relearn_alpha_ = AlphaTable(options_.relearn.alpha);
}

void ModularAgent::set_margins(const std::vector<double>& margins) {
  if (margins.size() != modules_.size()) {
    throw InputError("modular agent: key 'module_margins': expected one margin per module");
  }
  for (double m : margins) {
    if (!(m >= 0.0) || !std::isfinite(m)) {
      throw InputError("modular agent: key 'margin': margins must be finite and >= 0");
    }
  }
  options_.module_margins = margins;
  margins_ = margins;
}

std::vector<double> ModularAgent::learned_spreads(int i) const {
  const Module& m = module(i);
  std::vector<double> spreads;
  for (int s = 0; s < m.q.num_states(); ++s) {
    if (m.learner.state_visits(s) == 0) continue;
    RowStats st = stats_of(m.q.row(s), num_actions_);
    spreads.push_back(st.max - st.min);
  }
  return spreads;
}

double ModularAgent::mean_spread(int i) const {
  const std::vector<double> spreads = learned_spreads(i);
  double sum = 0;
  for (double v : spreads) sum += v;
  return spreads.empty() ? 0.0 : sum / static_cast<double>(spreads.size());
}

int ModularAgent::find_module(const std::string& name) const {
  for (int i = 0; i < num_modules(); ++i) {
    if (modules_[static_cast<size_t>(i)].name == name) return i;
  }
  return -1;
}

double ModularAgent::update_module(int i, const double* x, int a, double r, const double* x_next,
                                   StepEnd end, int steps) {
  Module& m = module(i);
  int s = m.cell(x);
  int s2 = end == StepEnd::kTerminated ? s : m.cell(x_next);
  return m.learner.update(m.q, s, a, r, s2, end, steps);
}

int ModularAgent::act_module(int i, const double* x, const Explorer& explorer,
                             std::mt19937_64& rng) const {
  const Module& m = module(i);
  return explorer.choose(m.q, m.cell(x), rng);
}

void ModularAgent::cells(const double* x, int* out) const {
  for (size_t i = 0; i < modules_.size(); ++i) out[i] = modules_[i].cell(x);
}

std::uint64_t ModularAgent::combined_index(const int* c) const {
  std::uint64_t idx = 0;
  for (size_t i = 0; i < modules_.size(); ++i) {
    idx += static_cast<std::uint64_t>(c[i]) * radix_stride_[i];
  }
  return idx;
}

int ModularAgent::area_of_cells(const int* c) const {
  const int n = num_modules();
  RowStats st[kMaxModules];
  for (int i = 0; i < n; ++i) st[i] = stats_of(module(i).q.row(c[i]), num_actions_);
  int best = kRelearnArea;
  double best_spread = -1.0;
  for (int i = 0; i < n; ++i) {
    const int g = st[i].greedy;
    bool accepted = true;
    for (int j = 0; j < n && accepted; ++j) {
      if (j == i) continue;
      accepted = st[j].max - module(j).q.value(c[j], g) <= margin(j);
    }
    if (!accepted) continue;
    double spread = st[i].max - st[i].min;
    if (spread > best_spread) {
      best_spread = spread;
      best = i;
    }
  }
  return best;
}

int ModularAgent::area(const double* x) const {
  int c[kMaxModules];
  cells(x, c);
  return area_of_cells(c);
}

AreaCounts ModularAgent::count_areas_over_product(std::uint64_t max_states) const {
  if (num_combined_ > max_states) {
    throw InputError("modular agent: the combined state space has " +
                     std::to_string(num_combined_) + " states, more than the limit " +
                     std::to_string(max_states) + "; count over sampled states instead");
  }
  AreaCounts out;
  out.module.assign(modules_.size(), 0);
  int c[kMaxModules] = {};
  const int n = num_modules();
  for (std::uint64_t k = 0; k < num_combined_; ++k) {
    int a = area_of_cells(c);
    if (a == kRelearnArea) {
      ++out.relearn;
    } else {
      ++out.module[static_cast<size_t>(a)];
    }
    ++out.total;
    for (int i = 0; i < n; ++i) {  // odometer, module 0 fastest
      if (++c[i] < module(i).quantiser.num_cells()) break;
      c[i] = 0;
    }
  }
  return out;
}

AreaCounts ModularAgent::count_areas(const Eigen::Ref<const Eigen::MatrixXd>& states) const {
  if (states.cols() < min_state_dim_) {
    throw InputError("modular agent: sampled states have " + std::to_string(states.cols()) +
                     " columns, the modules read up to index " +
                     std::to_string(min_state_dim_ - 1));
  }
  AreaCounts out;
  out.module.assign(modules_.size(), 0);
  Eigen::VectorXd row(states.cols());
  for (Eigen::Index r = 0; r < states.rows(); ++r) {
    row = states.row(r).transpose();
    int a = area(row.data());
    if (a == kRelearnArea) {
      ++out.relearn;
    } else {
      ++out.module[static_cast<size_t>(a)];
    }
    ++out.total;
  }
  return out;
}

void ModularAgent::initial_values(const int* c, double* out) const {
  for (int a = 0; a < num_actions_; ++a) out[a] = 0.0;
  for (size_t i = 0; i < modules_.size(); ++i) {
    const double* q = modules_[i].q.row(c[i]);
    for (int a = 0; a < num_actions_; ++a) out[a] += q[a];
  }
}

double ModularAgent::bootstrap_value(const int* c) const {
  double init[kMaxActions];
  const int ar = area_of_cells(c);
  if (ar != kRelearnArea) {
    initial_values(c, init);
    return init[module(ar).q.best_action(c[ar])];
  }
  const double* row = relearn_row_or_initial(c, init);
  double m = row[0];
  for (int a = 1; a < num_actions_; ++a) m = std::max(m, row[a]);
  return m;
}

const double* ModularAgent::relearn_row(std::uint64_t combined) const {
  auto it = row_of_.find(combined);
  if (it == row_of_.end()) return nullptr;
  return values_.data() + it->second * num_actions_;
}

const std::uint32_t* ModularAgent::relearn_visits(std::uint64_t combined) const {
  auto it = row_of_.find(combined);
  if (it == row_of_.end()) return nullptr;
  return visits_.data() + it->second * num_actions_;
}

void ModularAgent::set_relearn_row(std::uint64_t combined, const double* values,
                                   const std::uint32_t* visits) {
  if (combined >= num_combined_) {
    throw InputError("modular agent: re-learning row outside the combined state space");
  }
  for (int a = 0; a < num_actions_; ++a) {
    if (!std::isfinite(values[a])) {
      throw InputError("modular agent: re-learning row with a non-finite value");
    }
  }
  auto [it, inserted] = row_of_.try_emplace(combined, static_cast<std::int64_t>(row_of_.size()));
  if (inserted) {
    values_.resize(values_.size() + static_cast<size_t>(num_actions_));
    visits_.resize(visits_.size() + static_cast<size_t>(num_actions_), 0);
  }
  const size_t base = static_cast<size_t>(it->second * num_actions_);
  std::copy(values, values + num_actions_, values_.begin() + static_cast<std::ptrdiff_t>(base));
  std::copy(visits, visits + num_actions_, visits_.begin() + static_cast<std::ptrdiff_t>(base));
}

std::vector<std::uint64_t> ModularAgent::relearn_states() const {
  std::vector<std::uint64_t> keys;
  keys.reserve(row_of_.size());
  for (const auto& kv : row_of_) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());
  return keys;
}

const double* ModularAgent::relearn_row_or_initial(const int* c, double* init) const {
  const double* row = relearn_row(combined_index(c));
  if (row != nullptr) return row;
  initial_values(c, init);
  return init;
}

double* ModularAgent::relearn_row_or_init(std::uint64_t combined, const int* c) {
  auto [it, inserted] = row_of_.try_emplace(combined, static_cast<std::int64_t>(row_of_.size()));
  if (inserted) {
    values_.resize(values_.size() + static_cast<size_t>(num_actions_));
    visits_.resize(visits_.size() + static_cast<size_t>(num_actions_), 0);
    initial_values(c, values_.data() + it->second * num_actions_);
  }
  return values_.data() + it->second * num_actions_;
}

double ModularAgent::update_relearn(const double* x, int a, double r, const double* x_next,
                                    StepEnd end, int steps) {
  int c[kMaxModules], c2[kMaxModules];
  cells(x, c);
  if (end != StepEnd::kTerminated) {
    cells(x_next, c2);
  } else {
    std::copy(c, c + num_modules(), c2);
  }
  return update_relearn_cells(c, a, r, c2, end, steps);
}

double ModularAgent::update_relearn_cells(const int* c, int a, double r, const int* c2, StepEnd end,
                                          int steps) {
  if (area_of_cells(c) != kRelearnArea) return 0.0;
  const double boot = end == StepEnd::kTerminated ? 0.0 : bootstrap_value(c2);
  const std::uint64_t idx = combined_index(c);
  double* row = relearn_row_or_init(idx, c);
  std::uint32_t& n = visits_[static_cast<size_t>(row - values_.data()) + static_cast<size_t>(a)];
  const double alpha = relearn_alpha_(n, relearn_updates_);
  const double gamma =
      steps == 1 ? options_.relearn.gamma : std::pow(options_.relearn.gamma, steps);
  const double target = end == StepEnd::kTerminated ? r : r + gamma * boot;
  if (!std::isfinite(target)) {
    throw RunError("modular agent: re-learning area: " +
                   non_finite_target(static_cast<long long>(idx), a, r, boot));
  }
  const double before = row[a];
  row[a] = (1.0 - alpha) * row[a] + alpha * target;  // equation (3)
  if (n < std::numeric_limits<std::uint32_t>::max()) ++n;
  ++relearn_updates_;
  return target - before;
}

void ModularAgent::nudge_relearn(std::uint64_t combined, int a, double amount) {
  auto it = row_of_.find(combined);
  if (it == row_of_.end()) return;
  const size_t i = static_cast<size_t>(it->second * num_actions_ + a);
  values_[i] += relearn_alpha_(visits_[i], relearn_updates_) * amount;
}

int ModularAgent::relearn_greedy(const int* c) const {
  double init[kMaxActions];
  const double* row = relearn_row_or_initial(c, init);
  int best = 0;
  for (int a = 1; a < num_actions_; ++a) {
    if (row[a] > row[best]) best = a;
  }
  return best;
}

Decision ModularAgent::decide(const double* x, const Explorer& explorer,
                              std::mt19937_64& rng) const {
  int c[kMaxModules];
  cells(x, c);
  return decide_cells(c, explorer, rng);
}

Decision ModularAgent::decide_cells(const int* c, const Explorer& explorer,
                                    std::mt19937_64& rng) const {
  Decision d;
  d.area = area_of_cells(c);
  if (d.area != kRelearnArea) {
    d.action = explorer.choose(module(d.area).q.row(c[d.area]), num_actions_, rng, &d.explored);
    return d;
  }
  double init[kMaxActions];
  const double* row = relearn_row_or_initial(c, init);
  d.action = explorer.choose(row, num_actions_, rng, &d.explored);
  return d;
}

int ModularAgent::act_greedy(const double* x) const {
  int c[kMaxModules];
  cells(x, c);
  const int ar = area_of_cells(c);
  if (ar != kRelearnArea) return module(ar).q.best_action(c[ar]);
  return relearn_greedy(c);
}

nlohmann::json ModularAgent::to_json(const std::string& where) const {
  nlohmann::json mods = nlohmann::json::array();
  for (const Module& m : modules_) mods.push_back(m.to_json(where));
  std::vector<std::uint64_t> keys;
  keys.reserve(row_of_.size());
  for (const auto& kv : row_of_) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());
  nlohmann::json states = nlohmann::json::array(), values = nlohmann::json::array(),
                 visits = nlohmann::json::array();
  for (size_t k = 0; k < keys.size(); ++k) {
    const std::int64_t r = row_of_.at(keys[k]);
    nlohmann::json vrow = nlohmann::json::array(), nrow = nlohmann::json::array();
    for (int a = 0; a < num_actions_; ++a) {
      const size_t i = static_cast<size_t>(r * num_actions_ + a);
      if (!std::isfinite(values_[i]))  // the key is built only for the message
        require_finite_for_write(
            values_[i], where,
            "relearn.values[" + std::to_string(k) + "][" + std::to_string(a) + "]");
      vrow.push_back(values_[i]);
      nrow.push_back(visits_[i]);
    }
    states.push_back(keys[k]);
    values.push_back(std::move(vrow));
    visits.push_back(std::move(nrow));
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"options", options_.to_json()},
          {"modules", std::move(mods)},
          {"relearn",
           {{"num_updates", relearn_updates_},
            {"states", std::move(states)},
            {"values", std::move(values)},
            {"visits", std::move(visits)}}}};
}

ModularAgent ModularAgent::from_json(const nlohmann::json& j, const std::string& where) {
  expect_format(j, where, kFormat, kVersion);
  CoordinationOptions o =
      CoordinationOptions::from_json(member(j, where, "options"), where + ": options");
  const nlohmann::json& mods = member(j, where, "modules");
  if (!mods.is_array()) throw InputError(where + ": key 'modules': expected an array");
  std::vector<Module> modules;
  for (size_t i = 0; i < mods.size(); ++i) {
    modules.push_back(Module::from_json(mods[i], where + ": modules[" + std::to_string(i) + "]"));
  }
  // The constructor's checks (modules that disagree on actions, margins that
  // do not fit the modules) name no file; the file's name goes first.
  ModularAgent agent = [&] {
    try {
      return ModularAgent(std::move(modules), o);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }();
  const std::string w = where + ": relearn";
  const nlohmann::json& rl = member(j, where, "relearn");
  agent.relearn_updates_ = integer_in(member(rl, w, "num_updates"), w, "num_updates", 0,
                                      std::numeric_limits<long long>::max());
  const nlohmann::json& states = member(rl, w, "states");
  const nlohmann::json& values = member(rl, w, "values");
  const nlohmann::json& visits = member(rl, w, "visits");
  if (!states.is_array() || !values.is_array() || !visits.is_array() ||
      values.size() != states.size() || visits.size() != states.size()) {
    throw InputError(w + ": key 'states': states, values and visits must be arrays of one length");
  }
  const int na = agent.num_actions_;
  for (size_t k = 0; k < states.size(); ++k) {
    const std::string sk = "states[" + std::to_string(k) + "]";
    if (!states[k].is_number_unsigned() && !states[k].is_number_integer()) {
      throw InputError(w + ": key '" + sk + "': expected a combined state index");
    }
    if (states[k].is_number_integer() && !states[k].is_number_unsigned() &&
        states[k].get<long long>() < 0) {
      throw InputError(w + ": key '" + sk + "': negative combined state index");
    }
    const std::uint64_t idx = states[k].get<std::uint64_t>();
    if (idx >= agent.num_combined_) {
      throw InputError(w + ": key '" + sk + "': index outside the combined state space");
    }
    std::vector<double> v = finite_vector(values[k], w, "values[" + std::to_string(k) + "]");
    std::vector<int> n = int_vector(visits[k], w, "visits[" + std::to_string(k) + "]", 0,
                                    std::numeric_limits<int>::max());
    if (v.size() != static_cast<size_t>(na) || n.size() != static_cast<size_t>(na)) {
      throw InputError(w + ": key 'values[" + std::to_string(k) + "]': expected " +
                       std::to_string(na) + " entries");
    }
    if (!agent.row_of_.emplace(idx, static_cast<std::int64_t>(k)).second) {
      throw InputError(w + ": key '" + sk + "': duplicate combined state");
    }
    agent.values_.insert(agent.values_.end(), v.begin(), v.end());
    for (int c : n) agent.visits_.push_back(static_cast<std::uint32_t>(c));
  }
  return agent;
}

void ModularAgent::save(const std::filesystem::path& path) const {
  write_file_atomic(path, to_json(path.string()).dump() + "\n");
}

ModularAgent ModularAgent::load(const std::filesystem::path& path) {
  const std::string where = path.string();
  return from_json(parse_json(read_text_file(path), where), where);
}

}  // namespace cvarl::learn
