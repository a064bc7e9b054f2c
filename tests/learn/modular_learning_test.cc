// Modular RL end to end on a toy two-lane corridor: the task module learns
// to drive right, the collision module learns that driving into the obstacle
// costs -0.3, each alone; coordinated, the conflict in front of the obstacle
// lands in the re-learning area, and re-learning there finds the detour that
// neither module's greedy policy takes.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "cvarl/core/random.h"
#include "cvarl/learn/modular_agent.h"

namespace cvarl::learn {
namespace {

// Corridor x in 0..6, lanes 0 and 1; goal x = 6 (+1, terminal). Obstacle at
// (3, lane 0) when present. Actions: 0 right, 1 switch lane, others stay.
// Driving into the obstacle leaves the robot in place with -0.3.
struct Corridor {
  static constexpr int kObstacleX = 3, kObstacleLane = 0, kGoal = 6;
  bool obstacle = true;
  int x = 0, lane = 0;

  // Full state: [x, lane, obstacle x - x, same lane].
  std::array<double, 4> state() const {
    return {double(x), double(lane), double(kObstacleX - x), lane == kObstacleLane ? 1.0 : 0.0};
  }
  struct Result {
    double task = 0.0, collision = 0.0;
    bool done = false;
  };
  Result step(int a) {
    int nx = x, nl = lane;
    if (a == 0) ++nx;
    if (a == 1) nl = 1 - lane;
    Result r;
    if (obstacle && nx == kObstacleX && nl == kObstacleLane) {
      r.collision = -0.3;
      return r;
    }
    x = nx;
    lane = nl;
    if (x == kGoal) {
      r.task = 1.0;
      r.done = true;
    }
    return r;
  }
};

std::vector<double> steps(double lo, int n) {
  std::vector<double> e;
  for (int i = 0; i < n; ++i) e.push_back(lo + i);
  return e;
}

ModularAgent make_agent() {
  QLearnerOptions lo;
  lo.gamma = 0.9;
  std::vector<Module> mods;
  // Task: position only (it does not see the obstacle).
  mods.push_back(Module::make("task", {0}, Quantiser::from_edges(1, {steps(0.5, 6)}), lo));
  // Collision: relative position and same-lane flag.
  mods.push_back(
      Module::make("avoid", {2, 3}, Quantiser::from_edges(2, {steps(-5.5, 12), {0.5}}), lo));
  CoordinationOptions co;
  co.relearn = lo;
  return ModularAgent(std::move(mods), co);
}

// Greedy rollout from (0, lane 0): steps to the goal (or -1) and collisions.
std::pair<int, int> rollout(const ModularAgent& agent, int only_module) {
  Corridor w;
  int collisions = 0;
  for (int t = 0; t < 30; ++t) {
    auto x = w.state();
    int a = only_module >= 0
                ? agent.module(only_module).q.best_action(agent.module(only_module).cell(x.data()))
                : agent.act_greedy(x.data());
    auto r = w.step(a);
    collisions += r.collision < 0.0;
    if (r.done) return {t + 1, collisions};
  }
  return {-1, collisions};
}

TEST(ModularLearning, ReLearningResolvesTheConflictTheModulesCannot) {
  ModularAgent agent = make_agent();
  std::mt19937_64 rng(17);
  Explorer random_walk(ExplorerOptions::semi_uniform(1.0));
  // (1a) task module alone, without the obstacle, task reward only.
  for (int ep = 0; ep < 400; ++ep) {
    Corridor w;
    w.obstacle = false;
    w.x = uniform_int(rng, 6);
    for (int t = 0; t < 30; ++t) {
      auto x = w.state();
      int a = agent.act_module(0, x.data(), random_walk, rng);
      auto r = w.step(a);
      auto x2 = w.state();
      agent.update_module(0, x.data(), a, r.task, x2.data(), end_of(r.done, t == 29));
      if (r.done) break;
    }
  }
  // (1b) collision module alone, collision reward only.
  for (int ep = 0; ep < 400; ++ep) {
    Corridor w;
    w.x = uniform_int(rng, 6);
    w.lane = uniform_int(rng, 2);
    if (w.x == Corridor::kObstacleX && w.lane == Corridor::kObstacleLane) w.lane = 1;
    for (int t = 0; t < 30; ++t) {
      auto x = w.state();
      int a = agent.act_module(1, x.data(), random_walk, rng);
      auto r = w.step(a);
      auto x2 = w.state();
      agent.update_module(1, x.data(), a, r.collision, x2.data(), end_of(r.done, t == 29));
      if (r.done) break;
    }
  }
  // The task module alone drives into the obstacle and never arrives.
  auto [task_steps, task_collisions] = rollout(agent, 0);
  EXPECT_EQ(task_steps, -1);
  EXPECT_GT(task_collisions, 0);
  // In front of the obstacle the modules compete.
  Corridor front;
  front.x = 2;
  auto xf = front.state();
  EXPECT_EQ(agent.area(xf.data()), kRelearnArea);
  Corridor open_lane;
  open_lane.x = 2;
  open_lane.lane = 1;
  auto xo = open_lane.state();
  EXPECT_EQ(agent.area(xo.data()), 0);  // task applies; avoid is indifferent

  // (2-4) coordination with the combined reward, semi-uniform exploration.
  Explorer explorer(ExplorerOptions::semi_uniform(0.2));
  for (int ep = 0; ep < 300; ++ep) {
    Corridor w;
    for (int t = 0; t < 30; ++t) {
      auto x = w.state();
      Decision d = agent.decide(x.data(), explorer, rng);
      auto r = w.step(d.action);
      auto x2 = w.state();
      agent.update_relearn(x.data(), d.action, r.task + r.collision, x2.data(),
                           end_of(r.done, t == 29));
      if (r.done) break;
    }
  }
  EXPECT_GT(agent.num_relearn_states(), 0);
  EXPECT_LT(agent.num_relearn_states(), 10);  // only the conflict states
  auto [steps_taken, collisions] = rollout(agent, -1);
  EXPECT_EQ(collisions, 0);
  EXPECT_EQ(steps_taken, 7);  // 6 steps right + 1 lane change: the shortest safe path
}

}  // namespace
}  // namespace cvarl::learn
