// State sources (experiment/state_source.h): which targets each robot
// models, the segment layout of every source, and the CVA source's size and
// visibility entries.
#include "cvarl/experiment/state_source.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/sim_env.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

using world::Role;

// A stable model of order n for q outputs, history length l, with nonzero
// matrices so the state moves.
sysid::Model hand_model(int n, int q, int l, int seed) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::normal_distribution<double> g(0.0, 0.3);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = g(rng);
    return m;
  };
  sysid::Model m;
  m.l = l;
  m.n = n;
  m.m = 2;
  m.q = q;
  m.A = 0.5 * Eigen::MatrixXd::Identity(n, n);
  m.B = rnd(n, 2);
  m.C = rnd(q, n);
  m.D = Eigen::MatrixXd::Zero(q, 2);
  m.K = 0.1 * rnd(n, q);
  m.R = Eigen::MatrixXd::Identity(q, q);
  m.u_mean = Eigen::VectorXd::Zero(2);
  m.y_mean = Eigen::VectorXd::Zero(q);
  m.state_map = rnd(n, l * (2 + q));
  return m;
}

int feature_size_of(int target_index) {
  return target_index == 0 ? 4 : (target_index == 1 ? 11 : 5);
}

class StateSources : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_ = experiment_config_from_toml(testing::tiny_table(), "tiny.toml");
    spec_ = cfg_.world;
    passer_ = spec_.robot_index(Role::Passer);
    shooter_ = spec_.robot_index(Role::Shooter);
    ASSERT_GE(passer_, 0);
    ASSERT_GE(shooter_, 0);
  }
  std::vector<sysid::Model> models_for(int robot, const std::vector<int>& orders) const {
    std::vector<sysid::Model> out;
    auto targets = modelled_targets(spec_, robot);
    for (size_t k = 0; k < targets.size(); ++k) {
      out.push_back(hand_model(orders[k], feature_size_of(targets[k]), 2, static_cast<int>(k) + 1));
    }
    return out;
  }
  testing::QuietProgress quiet_;
  ExperimentConfig cfg_;
  world::WorldSpec spec_;
  int passer_ = 0, shooter_ = 1;
};

// Segments follow each other with no gap and cover the whole state.
void expect_contiguous(const StateSource& s, const std::vector<std::string>& names) {
  const auto& segs = s.segments();
  ASSERT_EQ(segs.size(), names.size());
  int off = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    EXPECT_EQ(segs[i].target, names[i]);
    EXPECT_EQ(segs[i].offset, off) << names[i];
    EXPECT_GT(segs[i].size, 0) << names[i];
    off += segs[i].size;
  }
  EXPECT_EQ(s.state().size(), off);
}

TEST_F(StateSources, ModelledTargetsOfShooterAndPasser) {
  EXPECT_EQ(modelled_targets(spec_, shooter_), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(modelled_targets(spec_, passer_), (std::vector<int>{0, 2}));
  EXPECT_EQ(target_name(spec_, shooter_, 0), "ball");
  EXPECT_EQ(target_name(spec_, shooter_, 1), "goal");
  EXPECT_EQ(target_name(spec_, shooter_, 2), "passer");
  EXPECT_EQ(target_name(spec_, passer_, 2), "shooter");
}

TEST_F(StateSources, CvaStateSizeIsSumOfKeptAxesPlusVisibility) {
  const int axes = 3;
  // Orders below, at and above `axes`.
  const std::vector<int> shooter_orders = {1, 3, 5}, passer_orders = {6, 2};
  auto s = make_cva_source(spec_, shooter_, models_for(shooter_, shooter_orders), axes);
  auto p = make_cva_source(spec_, passer_, models_for(passer_, passer_orders), axes);
  int want_s = 0, want_p = 0;
  for (int n : shooter_orders) want_s += std::min(axes, n) + 1;
  for (int n : passer_orders) want_p += std::min(axes, n) + 1;
  EXPECT_EQ(s->state().size(), want_s);
  EXPECT_EQ(p->state().size(), want_p);
  expect_contiguous(*s, {"ball", "goal", "passer"});
  expect_contiguous(*p, {"ball", "shooter"});
  for (size_t k = 0; k < shooter_orders.size(); ++k) {
    EXPECT_EQ(s->segments()[k].size, std::min(axes, shooter_orders[k]) + 1);
  }
  for (size_t k = 0; k < passer_orders.size(); ++k) {
    EXPECT_EQ(p->segments()[k].size, std::min(axes, passer_orders[k]) + 1);
  }
}

TEST_F(StateSources, CvaSourceNeedsOneModelPerTarget) {
  auto models = models_for(shooter_, {2, 2, 2});
  models.pop_back();
  EXPECT_THROW(make_cva_source(spec_, shooter_, models, 3), InputError);
}

TEST_F(StateSources, EverySourceHasContiguousNamedSegments) {
  for (auto make : {+[](const world::WorldSpec&w, int r) { return make_raw_source(w, r); },
                    +[](const world::WorldSpec&w, int r) { return make_true_source(w, r); },
                    +[](const world::WorldSpec&w, int r) { return make_window_source(w, r, 3); }}) {
    expect_contiguous(*make(spec_, shooter_), {"ball", "goal", "passer"});
    expect_contiguous(*make(spec_, passer_), {"ball", "shooter"});
  }
}

TEST_F(StateSources, WindowSourceIsWindowTimesRawPlusLastAction) {
  for (int robot : {passer_, shooter_}) {
    auto raw = make_raw_source(spec_, robot);
    for (int w : {1, 2, 4}) {
      auto win = make_window_source(spec_, robot, w);
      EXPECT_EQ(win->state().size(), w * raw->state().size() + 2) << "window " << w;
    }
  }
}

// On recorded simulation steps, each segment's last entry is 1 exactly when
// its target is visible, for the CVA and the raw source.
TEST_F(StateSources, VisibilityEntryFollowsTheObservation) {
  auto env = make_sim_env(spec_);
  auto data = record_random_trials(*env, 3, 11, 1, 8, "random");
  for (int robot : {passer_, shooter_}) {
    auto targets = modelled_targets(spec_, robot);
    std::vector<int> orders(targets.size(), 4);
    auto cva = make_cva_source(spec_, robot, models_for(robot, orders), 3);
    auto raw = make_raw_source(spec_, robot);
    for (StateSource* src : {cva.get(), raw.get()}) {
      Eigen::MatrixXd states = replay_states(*src, robot, data);
      Eigen::Index row = 0;
      int visible = 0, hidden = 0;
      for (const auto& trial : data) {
        for (const auto& step : trial) {
          for (size_t k = 0; k < targets.size(); ++k) {
            const Segment& seg = src->segments()[k];
            const bool vis = step.obs[static_cast<size_t>(robot)]
                                 .targets[static_cast<size_t>(targets[k])]
                                 .visible;
            (vis ? visible : hidden) += 1;
            ASSERT_EQ(states(row, seg.offset + seg.size - 1), vis ? 1.0 : 0.0)
                << "robot " << robot << " target " << seg.target << " row " << row;
          }
          ++row;
        }
      }
      EXPECT_EQ(row, states.rows());
      EXPECT_GT(visible, 0);
      EXPECT_GT(hidden, 0);
    }
  }
}

// The CVA state is a deterministic function of the history: a clone replays
// the same rows, and reset() forgets the previous trial.
TEST_F(StateSources, CvaSourceReplaysIdenticallyAfterResetAndClone) {
  auto env = make_sim_env(spec_);
  auto data = record_random_trials(*env, 2, 21, 1, 8, "random");
  auto src = make_cva_source(spec_, shooter_, models_for(shooter_, {3, 3, 3}), 3);
  Eigen::MatrixXd a = replay_states(*src, shooter_, data);
  auto copy = src->clone();
  Eigen::MatrixXd b = replay_states(*copy, shooter_, data);
  Eigen::MatrixXd c = replay_states(*src, shooter_, data);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(a == c);
  EXPECT_GT(a.cwiseAbs().maxCoeff(), 0.0);
}

// look_ahead puts each target's leading axes of its estimator's ahead()
// in place of the decision state, and leaves the
// visibility entries; the next observe() starts from the estimator again.
TEST_F(StateSources, CvaLookAheadIsEachModelsPredictionOfItsDecisionState) {
  auto env = make_sim_env(spec_);
  auto data = record_random_trials(*env, 1, 23, 1, 8, "random");
  const auto models = models_for(shooter_, {3, 2, 3});
  auto src = make_cva_source(spec_, shooter_, models, 2);
  std::vector<sysid::OnlineEstimator> est(models.begin(), models.end());
  const std::vector<world::Action> pending = {{1, 1}, {-1, 0}};
  std::vector<Eigen::VectorXd> u;
  for (const world::Action& a : pending) u.push_back((Eigen::VectorXd(2) << a.v, a.phi).finished());
  const auto targets = modelled_targets(spec_, shooter_);
  ASSERT_GT(data[0].size(), 12u);
  double moved = 0;
  for (size_t t = 0; t < 12; ++t) {
    const auto& step = data[0][t];
    const world::Observation& obs = step.obs[static_cast<size_t>(shooter_)];
    src->observe(obs, step.state);
    const Eigen::VectorXd now = src->state();
    src->look_ahead(pending);
    const Eigen::VectorXd& ahead = src->state();
    for (size_t i = 0; i < targets.size(); ++i) {
      const world::Features& f = obs.targets[static_cast<size_t>(targets[i])];
      Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(f.v.data(), f.size());
      if (!f.visible) y = models[i].C * est[i].state() + models[i].y_mean;
      est[i].observe(y);
      const Eigen::VectorXd want = est[i].ahead(u);
      const Segment& seg = src->segments()[i];
      const int axes = std::min(2, models[i].n);
      for (int k = 0; k < axes; ++k) EXPECT_NEAR(ahead[seg.offset + k], want[k], 1e-12);
      EXPECT_EQ(ahead[seg.visibility], now[seg.visibility]);
      moved = std::max(moved, std::abs(ahead[seg.offset] - now[seg.offset]));
    }
    const world::Action& a = step.actions[static_cast<size_t>(shooter_)];
    src->commit(a);
    for (auto& e : est) e.commit((Eigen::VectorXd(2) << a.v, a.phi).finished());
  }
  EXPECT_GT(moved, 1e-6);
}

}  // namespace
}  // namespace cvarl::experiment
