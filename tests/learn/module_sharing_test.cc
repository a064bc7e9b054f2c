// Module sharing (learn/module.h): a step on one cell also moves the cells
// that differ from it only on the shared axes. share 0.5 must be exactly
// linear Q on two one-hot features (the cell, and the cell without the
// shared axes) stepped by alpha / 2; the keys round-trip and bad ones fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/learn/modular_agent.h"
#include "cvarl/learn/module.h"

namespace cvarl::learn {
namespace {

// Axis 0: 4 bins (edges 1, 2, 3), axis 1: 3 bins (edges 1, 2); axis 0 is
// the fastest digit, so cell = bin0 + 4 bin1.
Module grid_module(double share, std::vector<int> shared, QLearnerOptions lo = {}) {
  Module m = Module::make("task", {0, 1}, Quantiser::from_edges(2, {{1, 2, 3}, {1, 2}}), lo);
  m.share = share;
  m.shared_axes = std::move(shared);
  return m;
}

TEST(ModuleSharing, SiblingsDifferOnlyOnTheSharedAxes) {
  Module m = grid_module(0.5, {1});
  EXPECT_EQ(m.siblings(6), (std::vector<int>{2, 6, 10}));  // bin0 2, any bin1
  Module m0 = grid_module(0.5, {0});
  EXPECT_EQ(m0.siblings(6), (std::vector<int>{4, 5, 6, 7}));  // bin1 1, any bin0
  Module both = grid_module(0.5, {0, 1});
  EXPECT_EQ(both.siblings(6).size(), 12u);
  Module none = grid_module(0.5, {});
  EXPECT_EQ(none.siblings(6), (std::vector<int>{6}));
}

TEST(ModuleSharing, AStepMovesTheSiblingsByTheShare) {
  std::vector<Module> mods;
  mods.push_back(grid_module(0.5, {1}));
  ModularAgent agent(std::move(mods));
  const double x[2] = {2.5, 0.5};  // cell 2
  // First visit: alpha 1, a terminal reward of 1 sets Q(2, 3) to 1.
  agent.update_module(0, x, 3, 1.0, x, StepEnd::kTerminated);
  const QTable& q = agent.module(0).q;
  EXPECT_DOUBLE_EQ(q.value(2, 3), 1.0);
  EXPECT_DOUBLE_EQ(q.value(6, 3), 0.5);
  EXPECT_DOUBLE_EQ(q.value(10, 3), 0.5);
  EXPECT_DOUBLE_EQ(q.value(3, 3), 0.0);  // another bin on the unshared axis
  EXPECT_DOUBLE_EQ(q.value(6, 2), 0.0);  // another action
  // Visit counts stay the updated pair's own.
  EXPECT_EQ(agent.module(0).learner.visits(2, 3), 1u);
  EXPECT_EQ(agent.module(0).learner.visits(6, 3), 0u);
}

TEST(ModuleSharing, HalfShareIsLinearQOnTheCellAndTheCoarseCell) {
  QLearnerOptions lo;
  lo.gamma = 0.9;
  lo.alpha.kind = LearningRateSchedule::Kind::kConstant;
  lo.alpha.alpha0 = 0.3;
  std::vector<Module> mods;
  mods.push_back(grid_module(0.5, {1}, lo));
  ModularAgent agent(std::move(mods));

  // The linear reference: w_coarse[bin0][a] + w_fine[cell][a].
  std::vector<std::array<double, kNumActions>> wc(4), wf(12);
  for (auto& r : wc) r.fill(0);
  for (auto& r : wf) r.fill(0);
  auto qlin = [&](int c, int a) { return wc[c % 4][a] + wf[c][a]; };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(0.0, 4.0), rew(-1.0, 1.0);
  for (int t = 0; t < 2000; ++t) {
    const double x[2] = {pos(rng), pos(rng) * 0.75}, x2[2] = {pos(rng), pos(rng) * 0.75};
    const int a = static_cast<int>(rng() % kNumActions);
    const double r = rew(rng);
    const bool terminal = rng() % 5 == 0;
    const Module& m = agent.module(0);
    const int c = m.cell(x), c2 = m.cell(x2);
    double boot = -1e300;
    for (int u = 0; u < kNumActions; ++u) boot = std::max(boot, qlin(c2, u));
    const double delta = (terminal ? r : r + 0.9 * boot) - qlin(c, a);
    wc[c % 4][a] += 0.15 * delta;
    wf[c][a] += 0.15 * delta;
    agent.update_module(0, x, a, r, x2, terminal ? StepEnd::kTerminated : StepEnd::kContinue);
  }
  for (int c = 0; c < 12; ++c) {
    for (int a = 0; a < kNumActions; ++a) {
      EXPECT_NEAR(agent.module(0).q.value(c, a), qlin(c, a), 1e-9) << c << " " << a;
    }
  }
}

TEST(ModuleSharing, NudgeSpreadsLikeAStep) {
  Module m = grid_module(0.25, {0});
  m.nudge(5, 1, 2.0);
  for (int c = 4; c < 8; ++c) EXPECT_DOUBLE_EQ(m.q.value(c, 1), c == 5 ? 2.0 : 0.5);
  EXPECT_DOUBLE_EQ(m.q.value(1, 1), 0.0);
  Module plain = grid_module(0.0, {0});
  plain.nudge(5, 1, 2.0);
  EXPECT_DOUBLE_EQ(plain.q.value(4, 1), 0.0);
}

TEST(ModuleSharing, TheKeysRoundTripAndBadOnesFail) {
  Module m = grid_module(0.4, {1});
  Module back = Module::from_json(m.to_json("t"), "f");
  EXPECT_DOUBLE_EQ(back.share, 0.4);
  EXPECT_EQ(back.shared_axes, std::vector<int>{1});

  nlohmann::json plain = grid_module(0.0, {}).to_json("t");
  EXPECT_FALSE(plain.contains("share"));  // files without sharing are as before
  EXPECT_EQ(Module::from_json(plain, "f").share, 0.0);

  auto fails = [&](nlohmann::json j, const std::string& what) {
    try {
      Module::from_json(j, "f.json");
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  nlohmann::json j = m.to_json("t");
  j["share"] = 1.5;
  fails(j, "key 'share'");
  j = m.to_json("t");
  j["shared_axes"] = {2};
  fails(j, "axis 2 outside [0, 2)");
  j["shared_axes"] = {1, 1};
  fails(j, "axis 1 twice");
  // A module built in code is checked when an agent takes it.
  std::vector<Module> mods;
  mods.push_back(grid_module(0.5, {5}));
  EXPECT_THROW(ModularAgent(std::move(mods)), InputError);
}

}  // namespace
}  // namespace cvarl::learn
