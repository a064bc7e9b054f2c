// ModularLearner with three modules: each module learns from its own reward
// channel, the re-learning area from their sum after coordinate(), relative
// margins are margin x mean spread per module, the JSON round trip is exact
// and transfer carries every module's values.
#include "cvarl/learn/modular_learner.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <stdexcept>
#include <vector>

#include "cvarl/core/error.h"

namespace cvarl::learn {
namespace {

// Three modules over a 3-entry state, module i reading entry i with two
// cells (below / above 0.5).
ModularAgent three_modules(double margin = 0.05) {
  QLearnerOptions lo;
  lo.gamma = 0.9;
  std::vector<Module> mods;
  const char* names[3] = {"m0", "m1", "m2"};
  for (int i = 0; i < 3; ++i) {
    mods.push_back(Module::make(names[i], {i}, Quantiser::from_edges(1, {{0.5}}), lo));
  }
  CoordinationOptions co;
  co.relearn = lo;
  co.margin = margin;
  return ModularAgent(std::move(mods), co);
}

bool all_zero(const QTable& q) {
  for (int s = 0; s < q.num_states(); ++s) {
    for (int a = 0; a < q.num_actions(); ++a) {
      if (q.value(s, a) != 0.0) return false;
    }
  }
  return true;
}

constexpr std::array<double, 3> kLow = {0.0, 0.0, 0.0};
constexpr std::array<double, 3> kHigh = {1.0, 1.0, 1.0};

TEST(ModularLearner, EachModuleLearnsOnlyFromItsOwnRewardChannel) {
  ModularLearner l(three_modules(), 0.0, 0.0);
  const std::array<double, 3> only_middle = {0.0, -0.5, 0.0};
  l.learn(kLow.data(), 2, only_middle, kHigh.data(), StepEnd::kTerminated, 1);
  EXPECT_TRUE(all_zero(l.agent().module(0).q));
  EXPECT_TRUE(all_zero(l.agent().module(2).q));
  EXPECT_LT(l.agent().module(1).q.value(0, 2), 0.0);

  // Exactly what ModularAgent::update_module gives each module with its
  // own reward.
  ModularAgent ref = three_modules();
  const std::array<double, 3> r = {0.25, -0.5, 0.75};
  ModularLearner l2(three_modules(), 0.0, 0.0);
  l2.learn(kLow.data(), 3, r, kHigh.data(), StepEnd::kContinue, 2);
  for (int i = 0; i < 3; ++i) {
    ref.update_module(i, kLow.data(), 3, r[static_cast<size_t>(i)], kHigh.data(),
                      StepEnd::kContinue, 2);
    EXPECT_EQ(l2.agent().module(i).q, ref.module(i).q) << "module " << i;
  }
  EXPECT_EQ(l2.agent().num_relearn_states(), 0);
}

TEST(ModularLearner, WrongRewardCountIsRefused) {
  ModularLearner l(three_modules(), 0.0, 0.0);
  const std::array<double, 2> two = {1.0, 0.0};
  const std::array<double, 4> four = {1.0, 0.0, 0.0, 0.0};
  EXPECT_THROW(l.learn(kLow.data(), 0, two, kHigh.data(), StepEnd::kTerminated, 1),
               std::invalid_argument);
  EXPECT_THROW(l.learn(kLow.data(), 0, four, kHigh.data(), StepEnd::kTerminated, 1),
               std::invalid_argument);
  EXPECT_TRUE(all_zero(l.agent().module(0).q));
}

// Module tables in cell 0 of every module that put the combined state
// (0, 0, 0) in the re-learning area: module 0 wants action 0, which module 1
// refuses; module 1's greedy action 1 is refused by module 2, whose greedy
// action 0 module 1 refuses.
void set_conflict(ModularLearner& l) {
  l.agent().module(0).q.value(0, 0) = 1.0;
  l.agent().module(1).q.value(0, 0) = -1.0;
  l.agent().module(2).q.value(0, 1) = -1.0;
}

TEST(ModularLearner, RelearningAreaLearnsTheSummedRewardAfterCoordinate) {
  ModularLearner l(three_modules(), 0.0, 0.0);
  set_conflict(l);
  l.coordinate();
  ASSERT_TRUE(l.coordinated());
  ASSERT_EQ(l.agent().area(kLow.data()), kRelearnArea);
  ModularAgent ref = l.agent();
  const std::array<double, 3> r = {0.25, 0.5, -0.125};
  l.learn(kLow.data(), 4, r, kHigh.data(), StepEnd::kContinue, 1);
  ref.update_relearn(kLow.data(), 4, 0.25 + 0.5 + -0.125, kHigh.data(), StepEnd::kContinue, 1);
  ASSERT_EQ(l.agent().num_relearn_states(), 1);
  int c[ModularAgent::kMaxModules];
  l.agent().cells(kLow.data(), c);
  const std::uint64_t idx = l.agent().combined_index(c);
  for (int a = 0; a < l.agent().num_actions(); ++a) {
    EXPECT_EQ(l.agent().relearn_row(idx)[a], ref.relearn_row(idx)[a]) << "action " << a;
  }
  // The modules are frozen: their tables are as before.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(l.agent().module(i).q, ref.module(i).q);
  // In a no-more-learning area (every module indifferent) nothing learns.
  ASSERT_NE(l.agent().area(kHigh.data()), kRelearnArea);
  l.learn(kHigh.data(), 4, r, kLow.data(), StepEnd::kTerminated, 1);
  EXPECT_EQ(l.agent().num_relearn_states(), 1);
}

TEST(ModularLearner, ModulesKeepLearningTheirOwnRewardsAtTheFloorRate) {
  ModularLearner l(three_modules(), 0.0, 0.0);
  set_conflict(l);
  l.coordinate();
  l.keep_modules_learning();
  EXPECT_TRUE(l.modules_learn());
  const std::uint32_t floor =
      ModularLearner::floor_visits(l.agent().module(0).learner.options().alpha);
  for (int i = 0; i < 3; ++i) EXPECT_GE(l.agent().module(i).learner.visits(1, 5), floor);
  const std::array<double, 3> r = {0.0, 0.0, 1.0};
  l.learn(kHigh.data(), 5, r, kLow.data(), StepEnd::kTerminated, 1);
  EXPECT_EQ(l.agent().module(0).q.value(1, 5), 0.0);
  EXPECT_EQ(l.agent().module(1).q.value(1, 5), 0.0);
  EXPECT_GT(l.agent().module(2).q.value(1, 5), 0.0);
  EXPECT_LT(l.agent().module(2).q.value(1, 5), 1.0);  // alpha below 1
}

TEST(ModularLearner, RelativeMarginsAreMarginTimesEachModulesMeanSpread) {
  ModularLearner l(three_modules(0.1), 0.0, 0.0, /*margin_relative=*/true);
  const std::array<double, 3> r = {1.0, -0.5, 0.25};
  l.learn(kLow.data(), 0, r, kHigh.data(), StepEnd::kTerminated, 1);
  l.learn(kHigh.data(), 1, r, kLow.data(), StepEnd::kTerminated, 1);
  std::vector<double> want;
  for (int i = 0; i < 3; ++i) want.push_back(0.1 * l.agent().mean_spread(i));
  EXPECT_GT(want[0], want[2]);  // the spreads differ, so the margins do
  l.coordinate();
  EXPECT_EQ(l.agent().options().module_margins, want);

  ModularLearner absolute(three_modules(0.1), 0.0, 0.0, /*margin_relative=*/false);
  absolute.learn(kLow.data(), 0, r, kHigh.data(), StepEnd::kTerminated, 1);
  absolute.coordinate();
  EXPECT_TRUE(absolute.agent().options().module_margins.empty());
}

// A learner at every stage setting: traces, relative margins, coordinated,
// modules learning, re-learned rows.
ModularLearner trained_learner() {
  ModularLearner l(three_modules(0.1), 0.5, 0.25, true);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Explorer ex(ExplorerOptions::semi_uniform(0.5));
  auto run = [&](int trials) {
    for (int t = 0; t < trials; ++t) {
      std::array<double, 3> x = {u(rng), u(rng), u(rng)};
      for (int k = 0; k < 5; ++k) {
        const int a = l.act(x.data(), ex, rng);
        const std::array<double, 3> x2 = {u(rng), u(rng), u(rng)};
        const std::array<double, 3> r = {a == 0 ? 1.0 : 0.0, a == 1 ? -1.0 : 0.0,
                                         a == 2 ? -0.5 : 0.1};
        l.learn(x.data(), a, r, x2.data(), k == 4 ? StepEnd::kTerminated : StepEnd::kContinue,
                1 + k % 2);
        x = x2;
      }
      l.end_trial();
    }
  };
  run(40);
  set_conflict(l);
  l.coordinate();
  l.keep_modules_learning();
  run(40);
  return l;
}

TEST(ModularLearner, JsonRoundTripOfThreeModulesIsExact) {
  const ModularLearner l = trained_learner();
  ASSERT_GT(l.agent().num_relearn_states(), 0);
  const nlohmann::json j = l.to_json();
  EXPECT_EQ(j["coordinated"], true);
  EXPECT_EQ(j["lambda"], 0.5);
  EXPECT_EQ(j["relearn_lambda"], 0.25);
  EXPECT_EQ(j["margin_relative"], true);
  EXPECT_EQ(j["modules_learn"], true);
  EXPECT_EQ(j["modules"].size(), 3u);
  const ModularLearner back = ModularLearner::from_json(j);
  EXPECT_EQ(back.to_json(), j);
  EXPECT_EQ(back.num_modules(), 3);
  EXPECT_TRUE(back.coordinated());

  // The loaded learner goes on exactly as the original.
  ModularLearner a = l, b = back;
  const std::array<double, 3> r = {0.5, -0.25, 0.125};
  for (ModularLearner* m : {&a, &b}) {
    m->learn(kLow.data(), 2, r, kHigh.data(), StepEnd::kContinue, 1);
    m->learn(kHigh.data(), 3, r, kLow.data(), StepEnd::kTerminated, 1);
  }
  EXPECT_EQ(a.to_json(), b.to_json());

  // A plain learner writes none of the optional keys.
  const nlohmann::json plain = ModularLearner(three_modules(), 0.0, 0.0).to_json();
  EXPECT_EQ(plain["coordinated"], false);
  for (const char* key : {"lambda", "relearn_lambda", "margin_relative", "modules_learn"}) {
    EXPECT_FALSE(plain.contains(key)) << key;
  }
}

TEST(ModularLearner, MalformedDocumentsAreInputErrors) {
  const nlohmann::json j = ModularLearner(three_modules(), 0.5, 0.0).to_json();
  nlohmann::json bad = j;
  bad["lambda"] = 1.5;
  EXPECT_THROW(ModularLearner::from_json(bad), InputError);
  bad = j;
  bad.erase("coordinated");
  EXPECT_THROW(ModularLearner::from_json(bad), InputError);
  bad = j;
  bad["modules_learn"] = 1;
  EXPECT_THROW(ModularLearner::from_json(bad), InputError);
  try {
    bad = j;
    bad["relearn_lambda"] = "x";
    ModularLearner::from_json(bad, "shooter.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "shooter.json: key 'relearn_lambda': expected a number in [0, 1]");
  }
}

TEST(ModularLearner, DescribeListsEveryModule) {
  std::vector<Module> mods;
  const int bins[] = {2, 3, 4};
  for (int i = 0; i < 3; ++i) {
    std::vector<double> edges;
    for (int k = 1; k < bins[i]; ++k) edges.push_back(k);
    mods.push_back(Module::make("m", {i}, Quantiser::from_edges(1, {edges})));
  }
  const ModularLearner l(ModularAgent(std::move(mods)), 0.0, 0.0);
  EXPECT_EQ(l.describe(), "modular: 2 x 3 x 4 cells, 0 re-learning states");
}

TEST(ModularLearner, TransferCarriesEveryModuleAndTheRelearnedRows) {
  const ModularLearner l = trained_learner();
  // Paired samples: the new layout reads the same entries in another order
  // (module i reads entry 2 - i), so a cell maps to the same cell.
  Eigen::MatrixXd old_states(8, 3), new_states(8, 3);
  for (int r = 0; r < 8; ++r) {
    for (int d = 0; d < 3; ++d) old_states(r, d) = (r >> d) & 1 ? 1.0 : 0.0;
    for (int d = 0; d < 3; ++d) new_states(r, 2 - d) = old_states(r, d);
  }
  QLearnerOptions lo;
  lo.gamma = 0.9;
  std::vector<Module> mods;
  const char* names[3] = {"m0", "m1", "m2"};
  for (int i = 0; i < 3; ++i) {
    mods.push_back(Module::make(names[i], {2 - i}, Quantiser::from_edges(1, {{0.5}}), lo));
  }
  CoordinationOptions co;
  co.relearn = lo;
  co.margin = 0.1;
  ModularLearner to(ModularAgent(std::move(mods), co), 0.0, 0.0);
  l.transfer_to(to, old_states, new_states);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(to.agent().module(i).q, l.agent().module(i).q);
  EXPECT_TRUE(to.coordinated());
  EXPECT_TRUE(to.margin_relative());
  EXPECT_EQ(to.agent().options().module_margins, l.agent().options().module_margins);
  EXPECT_EQ(to.agent().num_relearn_states(), l.agent().num_relearn_states());
  for (std::uint64_t idx : l.agent().relearn_states()) {
    ASSERT_NE(to.agent().relearn_row(idx), nullptr);
    for (int a = 0; a < l.agent().num_actions(); ++a) {
      EXPECT_EQ(to.agent().relearn_row(idx)[a], l.agent().relearn_row(idx)[a]);
    }
  }
  for (int r = 0; r < 8; ++r) {
    Eigen::VectorXd xo = old_states.row(r).transpose(), xn = new_states.row(r).transpose();
    EXPECT_EQ(to.key(xn.data()), l.key(xo.data()));
  }

  ModularLearner two(ModularAgent([] {
                       std::vector<Module> m;
                       m.push_back(Module::make("a", {0}, Quantiser::from_edges(1, {{0.5}})));
                       m.push_back(Module::make("b", {1}, Quantiser::from_edges(1, {{0.5}})));
                       return m;
                     }()),
                     0.0, 0.0);
  EXPECT_THROW(l.transfer_to(two, old_states, new_states), std::invalid_argument);
}

}  // namespace
}  // namespace cvarl::learn
