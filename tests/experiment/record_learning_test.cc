// learn_from_records (experiment/record_learning.h): an agent that learns
// from the record of trials it learned in itself ends where those trials
// left it (the replay finds the same decisions, rewards and endings), for
// the shooter's whole trials and the passer's up to its pass; a record that
// cannot bootstrap a truncated trial is refused.
#include "cvarl/experiment/record_learning.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/sim_env.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

using world::Role;

class RecordLearning : public ::testing::Test {
 protected:
  void SetUp() override {
    toml::table root = testing::tiny_table();
    root["world"].as_table()->insert_or_assign("step_limit", 200);
    cfg_ = experiment_config_from_toml(root, "tiny.toml");
    env_ = make_sim_env(cfg_.world);
    data_ = record_random_trials(*env_, 4, 100, 1, 8, "random");
    passer_ = static_cast<size_t>(cfg_.world.robot_index(Role::Passer));
    shooter_ = static_cast<size_t>(cfg_.world.robot_index(Role::Shooter));
  }

  Team make_team() const {
    Team team;
    for (int r = 0; r < static_cast<int>(cfg_.world.robots.size()); ++r) {
      auto src = make_raw_source(cfg_.world, r);
      Eigen::MatrixXd samples = replay_states(*src, r, data_);
      team.agents.push_back(make_modular_agent(
          src->segments(), cfg_.world.robots[static_cast<size_t>(r)].role, samples, cfg_.learn));
      team.sources.push_back(std::move(src));
    }
    return team;
  }

  TrialOptions options(int trials, int phase) const {
    TrialOptions o;
    o.trials = trials;
    o.run_seed = 11;
    o.phase = phase;
    o.eps_start = 0.5;
    o.eps_end = 0.2;
    o.gamma = cfg_.learn.gamma;
    o.max_hold = cfg_.learn.max_hold;
    return o;
  }

  RecordLearningOptions replay_options(bool pass_ends) const {
    RecordLearningOptions o;
    o.gamma = cfg_.learn.gamma;
    o.max_hold = cfg_.learn.max_hold;
    o.pass_ends_trial = pass_ends;
    return o;
  }

  // Robot `learner` learns online for `trials` trials (the other robot
  // `other`), recorded; a fresh copy of its agent then learns from the
  // record. Both end equal, and neither equals the agent they started from.
  void expect_replay_matches(size_t learner, Behaviour other, bool pass_ends, int phase) {
    Team online = make_team();
    Team offline = make_team();
    const std::string start = online.agents[learner]->to_json().dump();
    std::vector<Behaviour> b(2, other);
    b[learner] = Behaviour::Learn;
    TrialOptions opt = options(10, phase);
    opt.pass_ends_trial = pass_ends;
    std::vector<TrialRecord> rec;
    run_trials(*env_, online, b, opt, &rec);
    const std::string learned = online.agents[learner]->to_json().dump();
    ASSERT_NE(learned, start) << "the online learner did not learn: the check below is vacuous";
    const RecordLearningStats st =
        learn_from_records(*offline.agents[learner], *offline.sources[learner],
                           static_cast<int>(learner), cfg_.world, rec, replay_options(pass_ends));
    EXPECT_GT(st.transitions, 10);
    EXPECT_EQ(offline.agents[learner]->to_json().dump(), learned);
  }

  testing::QuietProgress quiet_;
  ExperimentConfig cfg_;
  std::unique_ptr<env::Env> env_;
  std::vector<TrialRecord> data_;
  size_t passer_ = 0, shooter_ = 1;
};

TEST_F(RecordLearning, ShootersOwnRecordGivesItsLearningBack) {
  expect_replay_matches(shooter_, Behaviour::Greedy, /*pass_ends=*/false, 3);
}

TEST_F(RecordLearning, PassersOwnRecordGivesItsLearningBackUpToThePass) {
  expect_replay_matches(passer_, Behaviour::Still, /*pass_ends=*/true, 2);
}

TEST_F(RecordLearning, RecordsCarryEachStepsOutcome) {
  Team team = make_team();
  std::vector<TrialRecord> rec;
  std::vector<Behaviour> b(2, Behaviour::Random);
  auto outcomes = run_trials(*env_, team, b, options(6, 1), &rec);
  ASSERT_EQ(rec.size(), outcomes.size());
  for (size_t k = 0; k < rec.size(); ++k) {
    const StepRecord& last = rec[k].back();
    EXPECT_TRUE(last.terminated || last.truncated) << "trial " << k;
    EXPECT_EQ(last.truncated, rec[k].size() == static_cast<size_t>(cfg_.world.step_limit));
    EXPECT_EQ(last.next_obs.size(), 2u);
    EXPECT_EQ(last.next_state.step, last.state.step + 1);
    for (size_t t = 0; t + 1 < rec[k].size(); ++t) {
      EXPECT_FALSE(rec[k][t].terminated || rec[k][t].truncated) << "trial " << k << " step " << t;
      EXPECT_TRUE(rec[k][t].next_obs.empty());
    }
  }
}

TEST_F(RecordLearning, TruncatedTrialWithoutItsLastObservationIsRefused) {
  Team team = make_team();
  std::vector<TrialRecord> rec = {data_.front()};
  rec[0].back().terminated = false;
  rec[0].back().truncated = true;
  rec[0].back().next_obs.clear();
  EXPECT_THROW(
      learn_from_records(*team.agents[shooter_], *team.sources[shooter_],
                         static_cast<int>(shooter_), cfg_.world, rec, replay_options(false)),
      std::invalid_argument);
}

}  // namespace
}  // namespace cvarl::experiment
