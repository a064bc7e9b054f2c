// Modular RL: the area classification of a hand-built two-module case, the
// re-learning initial values and bootstraps, acting, separate module
// updates, and the file round trip.
#include "cvarl/learn/modular_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"

namespace cvarl::learn {
namespace {

namespace fs = std::filesystem;

using Row = std::array<double, kNumActions>;

void set_row(QTable& q, int s, const Row& r) {
  for (int a = 0; a < kNumActions; ++a) q.set(s, a, r[static_cast<size_t>(a)]);
}

// Full state x = (task feature, collision feature). Module "task" reads
// x[0] with cells {x < 0, 0 <= x < 1, x >= 1}; module "avoid" reads x[1]
// with the same three cells.
//
// task cell 0: strongly prefers action 1          (spread 0.8)
// task cell 1: prefers action 3                   (spread 0.7)
// task cell 2: indifferent                        (spread 0)
// avoid cell 0: indifferent (no robot near)       (spread 0)
// avoid cell 1: action 1 collides (-0.3); prefers 2, accepts 3 (0.02 below)
// avoid cell 2: only action 3 is safe             (spread 1.0)
ModularAgent make_agent(QLearnerOptions relearn = {}) {
  Quantiser q3 = Quantiser::from_edges(1, {{0.0, 1.0}});
  Module task = Module::make("task", {0}, q3);
  Module avoid = Module::make("avoid", {1}, q3);
  set_row(task.q, 0, {0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2});
  set_row(task.q, 1, {0.1, 0.1, 0.1, 0.8, 0.1, 0.1, 0.1});
  set_row(task.q, 2, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  set_row(avoid.q, 0, {0, 0, 0, 0, 0, 0, 0});
  set_row(avoid.q, 1, {-0.1, -0.3, 0.1, 0.08, -0.1, -0.1, -0.1});
  set_row(avoid.q, 2, {-0.6, -0.6, -0.6, 0.4, -0.6, -0.6, -0.6});
  CoordinationOptions o;
  o.margin = 0.05;
  o.relearn = relearn;
  std::vector<Module> mods;
  mods.push_back(std::move(task));
  mods.push_back(std::move(avoid));
  return ModularAgent(std::move(mods), o);
}

// A full state whose cells are (task_cell, avoid_cell).
std::array<double, 2> state_of(int task_cell, int avoid_cell) {
  const double v[3] = {-0.5, 0.5, 1.5};
  return {v[task_cell], v[avoid_cell]};
}

constexpr int kTask = 0, kAvoid = 1;

TEST(ModularAgent, ClassifiesAgreementAndConflictIntoTheRightAreas) {
  ModularAgent agent = make_agent();
  // expected[task_cell][avoid_cell]
  const int expected[3][3] = {
      {kTask, kRelearnArea, kRelearnArea},  // task wants 1; avoid rejects 1 in cells 1, 2
      {kTask, kTask, kAvoid},               // avoid accepts 3 in cell 1; both pick 3 in cell 2,
                                            // avoid cares more (spread 1.0 > 0.7)
      {kTask, kAvoid, kAvoid},              // task indifferent: avoid's choice applies
  };
  for (int t = 0; t < 3; ++t) {
    for (int c = 0; c < 3; ++c) {
      int cells[2] = {t, c};
      EXPECT_EQ(agent.area_of_cells(cells), expected[t][c]) << "cells " << t << "," << c;
      auto x = state_of(t, c);
      EXPECT_EQ(agent.area(x.data()), expected[t][c]);
    }
  }
  AreaCounts n = agent.count_areas_over_product();
  EXPECT_EQ(n.total, 9);
  EXPECT_EQ(n.module[kTask], 4);
  EXPECT_EQ(n.module[kAvoid], 3);
  EXPECT_EQ(n.relearn, 2);
  Eigen::MatrixXd visited(3, 2);
  visited << -0.5, 0.5, -0.5, 1.5, 0.5, -3.0;
  AreaCounts s = agent.count_areas(visited);
  EXPECT_EQ(s.relearn, 2);
  EXPECT_EQ(s.module[kTask], 1);
  EXPECT_EQ(s.total, 3);
}

TEST(ModularAgent, ALargerMarginTurnsConflictIntoAgreement) {
  ModularAgent strict = make_agent();
  int cells[2] = {0, 1};
  EXPECT_EQ(strict.area_of_cells(cells), kRelearnArea);
  // avoid loses 0.4 by taking task's action 1 in its cell 1.
  std::vector<Module> mods = {strict.module(0), strict.module(1)};
  CoordinationOptions o;
  o.module_margins = {0.05, 0.5};
  ModularAgent tolerant(std::move(mods), o);
  EXPECT_EQ(tolerant.area_of_cells(cells), kTask);
}

TEST(ModularAgent, GreedyActionsComeFromTheAreasModuleOrTheSum) {
  ModularAgent agent = make_agent();
  auto x = state_of(0, 0);
  EXPECT_EQ(agent.act_greedy(x.data()), 1);  // X_task: task's greedy
  x = state_of(2, 1);
  EXPECT_EQ(agent.act_greedy(x.data()), 2);  // X_avoid: avoid's greedy
  x = state_of(0, 2);
  // X_rl, unlearned: argmax of task + avoid = {-0.4, 0.4, -0.4, 0.6, ...} -> 3.
  EXPECT_EQ(agent.act_greedy(x.data()), 3);
  std::mt19937_64 rng(1);
  Explorer greedy(ExplorerOptions::greedy());
  Decision d = agent.decide(x.data(), greedy, rng);
  EXPECT_EQ(d.area, kRelearnArea);
  EXPECT_EQ(d.action, 3);
  EXPECT_FALSE(d.explored);
}

TEST(ModularAgent, RelearningStartsFromTheSumAndBootstrapsFromNoMoreLearningValues) {
  QLearnerOptions rl;
  rl.gamma = 0.9;
  rl.alpha.kind = LearningRateSchedule::Kind::kConstant;
  rl.alpha.alpha0 = 0.5;
  rl.alpha.alpha_min = 0.0;
  ModularAgent agent = make_agent(rl);
  int c[2] = {0, 1};
  double init[kNumActions];
  agent.initial_values(c, init);
  const Row sum = {0.1, 0.7, 0.3, 0.28, 0.1, 0.1, 0.1};
  for (int a = 0; a < kNumActions; ++a) EXPECT_DOUBLE_EQ(init[a], sum[static_cast<size_t>(a)]);

  // From X_rl (0,1) with action 2 into X_task (1,1), where task's greedy
  // action 3 is executed: bootstrap = Q_task(1,3) + Q_avoid(1,3) = 0.88.
  int next[2] = {1, 1};
  EXPECT_DOUBLE_EQ(agent.bootstrap_value(next), 0.8 + 0.08);
  auto x = state_of(0, 1), x2 = state_of(1, 1);
  EXPECT_EQ(agent.num_relearn_states(), 0);
  agent.update_relearn(x.data(), 2, -0.3, x2.data(), StepEnd::kContinue);
  ASSERT_EQ(agent.num_relearn_states(), 1);
  const double* row = agent.relearn_row(agent.combined_index(c));
  ASSERT_NE(row, nullptr);
  EXPECT_DOUBLE_EQ(row[2], 0.5 * init[2] + 0.5 * (-0.3 + 0.9 * 0.88));
  for (int a : {0, 1, 3, 4, 5, 6}) EXPECT_EQ(row[a], init[a]) << a;  // untouched = initial
  // The cell-level form does the same.
  ModularAgent twin = make_agent(rl);
  twin.update_relearn_cells(c, 2, -0.3, next, StepEnd::kContinue);
  EXPECT_EQ(twin.relearn_row(twin.combined_index(c))[2], row[2]);

  // Into another X_rl state not yet learned: bootstraps from max of its sum.
  int other[2] = {0, 2};
  EXPECT_DOUBLE_EQ(agent.bootstrap_value(other), 0.6);  // 0.2 + 0.4 at action 3
  // Terminal: no bootstrap.
  agent.update_relearn(x.data(), 1, 1.0, x2.data(), StepEnd::kTerminated);
  EXPECT_DOUBLE_EQ(row[1], 0.5 * init[1] + 0.5 * 1.0);

  // No learning in a no-more-learning area, and no row is made for it.
  auto y = state_of(1, 0);
  EXPECT_EQ(agent.update_relearn(y.data(), 3, 1.0, y.data(), StepEnd::kTerminated), 0.0);
  EXPECT_EQ(agent.num_relearn_states(), 1);
  EXPECT_EQ(agent.num_relearn_updates(), 2);
}

// The re-learning rows are a Q table too; a target that
// is not finite is refused before a value changes.
TEST(ModularAgent, ANonFiniteRelearningTargetNeverReachesTheRows) {
  ModularAgent agent = make_agent();
  int c[2] = {0, 1}, next[2] = {1, 1};
  agent.update_relearn_cells(c, 2, -0.3, next, StepEnd::kContinue);
  const Row before = [&] {
    Row r;
    std::copy(agent.relearn_row(agent.combined_index(c)),
              agent.relearn_row(agent.combined_index(c)) + kNumActions, r.begin());
    return r;
  }();
  for (double r :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(agent.update_relearn_cells(c, 2, r, next, StepEnd::kContinue), RunError) << r;
  }
  const double* row = agent.relearn_row(agent.combined_index(c));
  for (int a = 0; a < kNumActions; ++a) EXPECT_EQ(row[a], before[static_cast<size_t>(a)]) << a;
  EXPECT_EQ(agent.num_relearn_updates(), 1);
}

TEST(ModularAgent, ModulesLearnSeparately) {
  ModularAgent agent = make_agent();
  QTable avoid_before = agent.module(kAvoid).q;
  auto x = state_of(1, 2), x2 = state_of(2, 2);
  const double before = agent.module(kTask).q.value(1, 4);
  agent.update_module(kTask, x.data(), 4, 1.0, x2.data(), StepEnd::kTerminated);
  EXPECT_EQ(agent.module(kTask).q.value(1, 4), 1.0);  // first visit: alpha = 1
  EXPECT_NE(before, 1.0);
  EXPECT_EQ(agent.module(kAvoid).q, avoid_before);
  EXPECT_EQ(agent.module(kTask).learner.visits(1, 4), 1u);
  EXPECT_EQ(agent.find_module("avoid"), kAvoid);
  EXPECT_EQ(agent.find_module("nope"), -1);
}

TEST(ModularAgent, FileRoundTripIsIdenticalAndRefusesNonFiniteValues) {
  fs::path dir = fs::temp_directory_path() / "cvarl_learn_modular";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ModularAgent agent = make_agent();
  auto a = state_of(0, 1), b = state_of(0, 2), c = state_of(2, 2);
  agent.update_relearn(a.data(), 2, -0.3, b.data(), StepEnd::kContinue);
  agent.update_relearn(b.data(), 3, 0.0, c.data(), StepEnd::kTruncated);
  agent.save(dir / "agent.json");
  ModularAgent back = ModularAgent::load(dir / "agent.json");
  EXPECT_EQ(back.to_json().dump(), agent.to_json().dump());
  EXPECT_EQ(back.num_relearn_states(), 2);
  for (auto x : {a, b, c}) EXPECT_EQ(back.act_greedy(x.data()), agent.act_greedy(x.data()));

  agent.module(kAvoid).q.set(2, 5, std::numeric_limits<double>::quiet_NaN());
  try {
    agent.save(dir / "nan.json");
    ADD_FAILURE() << "NaN written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("values[2][5]"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "nan.json"));

  std::string text = read_text_file(dir / "agent.json");
  nlohmann::json j = nlohmann::json::parse(text);
  j["relearn"]["values"][0][2] = nullptr;
  write_file_atomic(dir / "null.json", j.dump());
  try {
    ModularAgent::load(dir / "null.json");
    ADD_FAILURE() << "null value loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("null.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("values[0][2]"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cvarl::learn

namespace cvarl::learn {
namespace {

// Relative margins: each module's margin as a fraction of the mean spread
// of its learned rows. The task module's spreads are 0.8, 0.7 and 0 once
// every row has visits.
TEST(ModularAgentMargins, MeanSpreadCountsOnlyLearnedRowsAndSetMarginsReclassifies) {
  ModularAgent agent = make_agent();
  EXPECT_EQ(agent.mean_spread(0), 0.0);  // nothing learned yet
  Module& task = agent.module(0);
  task.learner = QLearner(3, kNumActions, task.learner.options());
  QTable scratch(3, kNumActions);
  task.learner.update(scratch, 0, 0, 0.0, 0, StepEnd::kTerminated);  // rows 0 and 1 learned
  task.learner.update(scratch, 1, 0, 0.0, 1, StepEnd::kTerminated);
  EXPECT_DOUBLE_EQ(agent.mean_spread(0), 0.75);  // spreads {0.8, 0.7}
  task.learner.update(scratch, 2, 0, 0.0, 2, StepEnd::kTerminated);
  EXPECT_DOUBLE_EQ(agent.mean_spread(0), 0.5);  // {0.8, 0.7, 0}

  agent.set_margins({0.01, 0.01});
  EXPECT_EQ(agent.options().module_margins, (std::vector<double>{0.01, 0.01}));
  // (task 1, avoid 1): task's greedy 3 costs avoid 0.02 > 0.01 and avoid's
  // greedy 2 costs task 0.7: nobody is applicable any more.
  const auto x = state_of(1, 1);
  EXPECT_EQ(agent.area(x.data()), kRelearnArea);
  agent.set_margins({0.05, 0.05});
  EXPECT_EQ(agent.area(x.data()), 0);  // back to the default classification
  EXPECT_THROW(agent.set_margins({0.05}), InputError);
  EXPECT_THROW(agent.set_margins({0.05, -1.0}), InputError);
  EXPECT_THROW(agent.set_margins({0.05, std::nan("")}), InputError);
}

}  // namespace
}  // namespace cvarl::learn
