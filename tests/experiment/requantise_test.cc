// [learn] transfer = "requantise" (Agent::requantise): the same agent with
// its quantiser edges refitted on new states. A shift of every continuous
// entry (a camera mounted elsewhere) must leave each state in the cell of
// the same rank, and the values untouched.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/experiment/agent.h"

namespace cvarl::experiment {
namespace {

// Ball, goal and passer: one continuous entry each and a visibility entry;
// the ball is out of view in a fifth of the rows.
std::vector<Segment> segments() {
  return {{"ball", 0, 2, 1}, {"goal", 2, 2, 3}, {"passer", 4, 2, 5}};
}

Eigen::MatrixXd samples(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd s(3000, 6);
  for (Eigen::Index r = 0; r < s.rows(); ++r) {
    for (int t = 0; t < 3; ++t) {
      s(r, 2 * t) = n(rng);
      s(r, 2 * t + 1) = t == 0 && u(rng) < 0.2 ? 0.0 : 1.0;
    }
  }
  return s;
}

LearnConfig config() {
  LearnConfig c;
  c.bins = 4;
  c.goal_axes = -1;
  return c;
}

TEST(Requantise, AShiftedAndStretchedCameraKeepsEveryStateInTheCellOfTheSameRank) {
  const Eigen::MatrixXd sim = samples(1);
  auto agent = make_modular_agent(segments(), world::Role::Shooter, sim, config());
  std::mt19937_64 rng(2);
  for (Eigen::Index r = 0; r < 200; ++r) {  // some values to carry
    const Eigen::VectorXd x = sim.row(r).transpose(), x2 = sim.row(r + 1).transpose();
    agent->learn(x, static_cast<int>(rng() % 7), {r % 3 == 0 ? 1.0 : 0.0, 0.0}, x2, r % 3 == 0, 1);
  }
  // The real camera: every continuous entry 1.5 x and 0.7 higher, the
  // visibility entries as they were.
  Eigen::MatrixXd real = sim;
  for (int c : {0, 2, 4}) real.col(c) = (1.5 * sim.col(c)).array() + 0.7;
  auto moved = agent->requantise(segments(), real);

  int same_old = 0;
  for (Eigen::Index r = 0; r < sim.rows(); ++r) {
    const Eigen::VectorXd xs = sim.row(r).transpose(), xr = real.row(r).transpose();
    ASSERT_EQ(moved->key(xr), agent->key(xs)) << "row " << r;
    same_old += agent->key(xr) == agent->key(xs);
  }
  // Without the refit most states land elsewhere (the test can see it).
  EXPECT_LT(same_old, sim.rows() / 2);
  // The values are carried as they are.
  const nlohmann::json a = agent->to_json(), b = moved->to_json();
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a["modules"][i]["q_table"], b["modules"][i]["q_table"]);
    EXPECT_NE(a["modules"][i]["quantiser"], b["modules"][i]["quantiser"]);
  }
}

TEST(Requantise, ARarelySeenAxisKeepsItsEdgesAndTabularAgentsRefuse) {
  const Eigen::MatrixXd sim = samples(3);
  auto agent = make_modular_agent(segments(), world::Role::Shooter, sim, config());
  Eigen::MatrixXd real = sim;
  real.col(0).array() += 5.0;
  real.col(1).setZero();  // the ball never in view: its edges cannot be refitted
  real.col(1).head(10).setOnes();
  auto moved = agent->requantise(segments(), real);
  EXPECT_EQ(agent->to_json()["modules"][0]["quantiser"]["edges"][0],
            moved->to_json()["modules"][0]["quantiser"]["edges"][0]);

  auto tab = make_tabular_agent(segments(), sim, config());
  EXPECT_THROW(tab->requantise(segments(), real), InputError);
}

}  // namespace
}  // namespace cvarl::experiment
