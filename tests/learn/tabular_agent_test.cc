// TabularAgent: learning through the quantiser and the file round trip.
#include "cvarl/learn/tabular_agent.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/random.h"

namespace cvarl::learn {
namespace {

namespace fs = std::filesystem;

// A 1-D walk on [0, 4): action 1 adds 1, action 0 subtracts 1, the others
// stay; reaching 4 ends with reward 1. Cells by the integer part.
TEST(TabularAgent, LearnsTheWalkThroughItsQuantiserAndRoundTrips) {
  QLearnerOptions o;
  o.gamma = 0.9;
  TabularAgent agent(Quantiser::from_edges(1, {{1.0, 2.0, 3.0}}), o);
  ASSERT_EQ(agent.q().num_states(), 4);
  Explorer explore(ExplorerOptions::semi_uniform(1.0));
  std::mt19937_64 rng(2);
  for (int ep = 0; ep < 2000; ++ep) {
    double x = 0.5 + uniform_int(rng, 4);
    for (int t = 0; t < 40; ++t) {
      int a = agent.act(&x, explore, rng);
      double x2 = a == 1 ? x + 1.0 : a == 0 ? std::max(0.5, x - 1.0) : x;
      bool done = x2 > 4.0;
      agent.update(&x, a, done ? 1.0 : 0.0, &x2, end_of(done, t == 39));
      if (done) break;
      x = x2;
    }
  }
  for (double x : {0.5, 1.5, 2.5, 3.5}) {
    EXPECT_EQ(agent.act_greedy(&x), 1) << x;
    EXPECT_NEAR(agent.q().max_value(agent.state(&x)), std::pow(0.9, 3.5 - x), 1e-3);
  }
  fs::path p = fs::temp_directory_path() / "cvarl_learn_tabular.json";
  agent.save(p);
  TabularAgent back = TabularAgent::load(p);
  EXPECT_EQ(back.q(), agent.q());
  EXPECT_EQ(back.to_json().dump(), agent.to_json().dump());
  fs::remove(p);
}

}  // namespace
}  // namespace cvarl::learn
