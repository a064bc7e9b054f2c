// What a modular agent's modules read and how their quantisers are fitted
// (experiment/agents.cc): visibility entries really split the state, bin
// edges come from the rows where the target is in view, flickering axes are
// dropped, and the shoot module reads as much of the goal as goal_axes says.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cvarl/experiment/agent.h"

namespace cvarl::experiment {
namespace {

// Three targets of four entries each: three continuous axes and the
// visibility entry last, as the CVA and raw sources lay them out.
std::vector<Segment> segments() {
  return {{"ball", 0, 4, 3}, {"goal", 4, 4, 7}, {"passer", 8, 4, 11}};
}

// Per target: axis 0 a slow random walk (in view: within [-1, 1]; out of
// view: far away, at 50), axis 1 white noise, axis 2 another slow walk; the
// target is in view one row in ten.
Eigen::MatrixXd samples(int rows = 4000) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd s(rows, 12);
  double walk[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  for (int r = 0; r < rows; ++r) {
    for (int t = 0; t < 3; ++t) {
      const bool seen = (r / 20) % 10 == 0;  // runs of 20 rows in view
      for (int k = 0; k < 2; ++k) {
        walk[t][k] = std::clamp(walk[t][k] + 0.02 * g(rng), -1.0, 1.0);
      }
      s(r, 4 * t) = seen ? walk[t][0] : 50.0;
      s(r, 4 * t + 1) = g(rng);
      s(r, 4 * t + 2) = walk[t][1];
      s(r, 4 * t + 3) = seen ? 1.0 : 0.0;
    }
  }
  return s;
}

struct ModuleView {
  std::vector<int> dims;
  std::vector<std::vector<double>> edges;
};

ModuleView module(const Agent& agent, int i) {
  const nlohmann::json j = agent.to_json()["modules"][static_cast<size_t>(i)];
  return {j["dims"].get<std::vector<int>>(),
          j["quantiser"]["edges"].get<std::vector<std::vector<double>>>()};
}

LearnConfig config(double min_autocorrelation, int goal_axes) {
  LearnConfig c;
  c.bins = 4;
  c.min_autocorrelation = min_autocorrelation;
  c.goal_axes = goal_axes;
  return c;
}

TEST(ModuleState, VisibilityEntriesSplitEvenWhenMostRowsAreOutOfView) {
  auto agent = make_modular_agent(segments(), world::Role::Shooter, samples(), config(-1.0, 60));
  const ModuleView shoot = module(*agent, 0);
  ASSERT_EQ(shoot.dims, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  // 90 % of the rows are 0: a median edge would merge both values into one bin.
  EXPECT_EQ(shoot.edges[3], std::vector<double>{0.5});
  EXPECT_EQ(shoot.edges[7], std::vector<double>{0.5});
}

TEST(ModuleState, EdgesComeFromTheRowsWhereTheTargetIsInView) {
  auto agent = make_modular_agent(segments(), world::Role::Shooter, samples(), config(-1.0, 60));
  const ModuleView shoot = module(*agent, 0);
  ASSERT_EQ(shoot.edges[0].size(), 3u);
  // Out-of-view rows sit at 50 and are 90 % of the data; the in-view ones
  // are within [-1, 1], and so must every edge be.
  for (double e : shoot.edges[0]) {
    EXPECT_GE(e, -1.0);
    EXPECT_LE(e, 1.0);
  }
}

TEST(ModuleState, AFlickeringAxisEndsTheTargetsAxes) {
  auto agent = make_modular_agent(segments(), world::Role::Shooter, samples(), config(0.9, 60));
  // Axis 1 of each target is white noise (autocorrelation ~0): the leading
  // axis and the visibility entry are kept, axis 2 is cut with it.
  EXPECT_EQ(module(*agent, 0).dims, (std::vector<int>{0, 3, 4, 7}));
  EXPECT_EQ(module(*agent, 1).dims, (std::vector<int>{8, 11}));  // avoid: the passer
}

TEST(ModuleState, GoalAxesLimitsWhatTheShootModuleReadsOfTheGoal) {
  const Eigen::MatrixXd s = samples();
  auto none = make_modular_agent(segments(), world::Role::Shooter, s, config(-1.0, -1));
  EXPECT_EQ(module(*none, 0).dims, (std::vector<int>{0, 1, 2, 3}));
  auto vis = make_modular_agent(segments(), world::Role::Shooter, s, config(-1.0, 0));
  EXPECT_EQ(module(*vis, 0).dims, (std::vector<int>{0, 1, 2, 3, 7}));
  auto one = make_modular_agent(segments(), world::Role::Shooter, s, config(-1.0, 1));
  EXPECT_EQ(module(*one, 0).dims, (std::vector<int>{0, 1, 2, 3, 4, 7}));
  // The passer's pass module never reads the goal (it models the ball and
  // the shooter); here "passer" is the other robot's segment.
  auto passer = make_modular_agent(segments(), world::Role::Passer, s, config(-1.0, 60));
  EXPECT_EQ(module(*passer, 0).dims, (std::vector<int>{0, 1, 2, 3, 8, 9, 10, 11}));
}

}  // namespace
}  // namespace cvarl::experiment
