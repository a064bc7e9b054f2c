// run_trials (experiment/protocol.h): the learning schedule's harness. A
// frozen robot's agent is untouched, a still robot never moves, decisions are
// held between decision points, the same seed gives the same trials, and
// trial_seed is a pure function of its inputs.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "cvarl/experiment/agent.h"
#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/sim_env.h"
#include "cvarl/experiment/state_source.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

using world::Role;

class RunTrials : public ::testing::Test {
 protected:
  void SetUp() override {
    toml::table root = testing::tiny_table();
    root["world"].as_table()->insert_or_assign("step_limit", 300);
    cfg_ = experiment_config_from_toml(root, "tiny.toml");
    env_ = make_sim_env(cfg_.world);
    data_ = record_random_trials(*env_, 4, 100, 1, 8, "random");
    passer_ = static_cast<size_t>(cfg_.world.robot_index(Role::Passer));
    shooter_ = static_cast<size_t>(cfg_.world.robot_index(Role::Shooter));
  }

  // Raw-feature sources and agents fitted on the replayed random trials.
  Team make_team(bool modular) const {
    Team team;
    for (int r = 0; r < static_cast<int>(cfg_.world.robots.size()); ++r) {
      auto src = make_raw_source(cfg_.world, r);
      Eigen::MatrixXd samples = replay_states(*src, r, data_);
      team.agents.push_back(modular
                                ? make_modular_agent(src->segments(),
                                                     cfg_.world.robots[static_cast<size_t>(r)].role,
                                                     samples, cfg_.learn)
                                : make_tabular_agent(src->segments(), samples, cfg_.learn));
      team.sources.push_back(std::move(src));
    }
    return team;
  }

  TrialOptions options(int trials, int phase) const {
    TrialOptions o;
    o.trials = trials;
    o.run_seed = 7;
    o.phase = phase;
    o.eps_start = 0.3;
    o.eps_end = 0.05;
    o.gamma = cfg_.learn.gamma;
    o.max_hold = cfg_.learn.max_hold;
    return o;
  }

  std::vector<Behaviour> behaviour(Behaviour passer, Behaviour shooter) const {
    std::vector<Behaviour> b(cfg_.world.robots.size(), Behaviour::Still);
    b[passer_] = passer;
    b[shooter_] = shooter;
    return b;
  }

  testing::QuietProgress quiet_;
  ExperimentConfig cfg_;
  std::unique_ptr<env::Env> env_;
  std::vector<TrialRecord> data_;
  size_t passer_ = 0, shooter_ = 1;
};

// Poses, ball and actions of every step, printed exactly.
std::string trajectory_text(const std::vector<TrialRecord>& trials) {
  std::string out;
  char buf[128];
  for (const auto& trial : trials) {
    for (const auto& s : trial) {
      for (const auto& r : s.state.robots) {
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g ", r.pose.x, r.pose.y, r.pose.theta);
        out += buf;
      }
      std::snprintf(buf, sizeof buf, "%.17g %.17g |", s.state.ball.x, s.state.ball.y);
      out += buf;
      for (const auto& a : s.actions)
        out += std::to_string(a.v) + "," + std::to_string(a.phi) + " ";
      out += "\n";
    }
    out += "--\n";
  }
  return out;
}

TEST_F(RunTrials, ShooterLearningLeavesTheGreedyPasserUnchanged) {
  Team team = make_team(/*modular=*/true);
  const std::string passer_before = team.agents[passer_]->to_json().dump();
  const std::string shooter_before = team.agents[shooter_]->to_json().dump();
  auto outcomes =
      run_trials(*env_, team, behaviour(Behaviour::Greedy, Behaviour::Learn), options(8, 3));
  ASSERT_EQ(outcomes.size(), 8u);
  EXPECT_EQ(team.agents[passer_]->to_json().dump(), passer_before)
      << "the frozen passer's agent changed while the shooter learned";
  EXPECT_NE(team.agents[shooter_]->to_json().dump(), shooter_before)
      << "the learning shooter's agent did not change";
}

TEST_F(RunTrials, PasserLearningLeavesTheStillShooterUnchanged) {
  Team team = make_team(/*modular=*/false);
  const std::string passer_before = team.agents[passer_]->to_json().dump();
  const std::string shooter_before = team.agents[shooter_]->to_json().dump();
  TrialOptions opt = options(8, 2);
  opt.pass_ends_trial = true;
  run_trials(*env_, team, behaviour(Behaviour::Learn, Behaviour::Still), opt);
  EXPECT_EQ(team.agents[shooter_]->to_json().dump(), shooter_before);
  EXPECT_NE(team.agents[passer_]->to_json().dump(), passer_before);
}

TEST_F(RunTrials, StillRobotOnlyEverStops) {
  Team team = make_team(/*modular=*/true);
  std::vector<TrialRecord> rec;
  auto outcomes =
      run_trials(*env_, team, behaviour(Behaviour::Learn, Behaviour::Still), options(5, 2), &rec);
  ASSERT_EQ(rec.size(), outcomes.size());
  size_t passer_moving = 0, steps = 0;
  for (const auto& trial : rec) {
    for (const auto& s : trial) {
      ASSERT_EQ(s.actions.size(), 2u);
      EXPECT_EQ(s.actions[shooter_], world::kActions[0]) << "still robot moved";
      passer_moving += s.actions[passer_] == world::kActions[0] ? 0 : 1;
      ++steps;
    }
  }
  ASSERT_GT(steps, 0u);
  EXPECT_GT(passer_moving, 0u) << "the learning robot never moved: the check above is vacuous";
}

TEST_F(RunTrials, RecordHoldsEveryStepOfEveryTrial) {
  Team team = make_team(/*modular=*/false);
  std::vector<TrialRecord> rec;
  auto outcomes =
      run_trials(*env_, team, behaviour(Behaviour::Random, Behaviour::Random), options(6, 1), &rec);
  ASSERT_EQ(outcomes.size(), 6u);
  ASSERT_EQ(rec.size(), 6u);
  for (size_t k = 0; k < rec.size(); ++k) {
    EXPECT_EQ(static_cast<int>(rec[k].size()), outcomes[k].steps) << "trial " << k;
    EXPECT_LE(outcomes[k].steps, cfg_.world.step_limit);
    EXPECT_EQ(rec[k].front().state.step, 0);
    for (const auto& s : rec[k]) {
      ASSERT_EQ(s.obs.size(), 2u);
      ASSERT_EQ(s.state.robots.size(), 2u);
    }
  }
  Evaluation e = summarise(outcomes);
  EXPECT_EQ(e.trials, 6);
  double steps = 0;
  for (const auto& o : outcomes) steps += o.steps;
  EXPECT_DOUBLE_EQ(e.avg_steps, steps / 6);
}

TEST_F(RunTrials, SameSeedSameTrialsOtherPhaseOtherTrials) {
  auto run = [&](int phase, std::string* agents) {
    Team team = make_team(/*modular=*/true);
    std::vector<TrialRecord> rec;
    run_trials(*env_, team, behaviour(Behaviour::Learn, Behaviour::Explore), options(4, phase),
               &rec);
    *agents = team.agents[0]->to_json().dump() + team.agents[1]->to_json().dump();
    return trajectory_text(rec);
  };
  std::string a1, a2, a3;
  const std::string t1 = run(3, &a1), t2 = run(3, &a2), t3 = run(4, &a3);
  EXPECT_EQ(t1, t2);
  EXPECT_EQ(a1, a2);
  EXPECT_NE(t1, t3);
}

// Decisions: the action of a robot with an agent changes only when its
// discrete state (the agent's key) changes or max_hold steps have passed.
// Returns, over steps whose key equals the previous step's, how many there
// were and how many changed the action; fails on a change without a reason
// when `max_hold` is larger than any trial.
struct HoldCount {
  int same_key = 0;
  int changed = 0;
};
HoldCount count_holds(const std::vector<TrialRecord>& rec, StateSource& src, const Agent& agent,
                      int robot) {
  HoldCount c;
  for (const auto& trial : rec) {
    Eigen::MatrixXd states = replay_states(src, robot, {trial});
    for (size_t t = 1; t < trial.size(); ++t) {
      const Eigen::VectorXd s0 = states.row(static_cast<Eigen::Index>(t - 1)).transpose();
      const Eigen::VectorXd s1 = states.row(static_cast<Eigen::Index>(t)).transpose();
      if (agent.key(s0) != agent.key(s1)) continue;
      ++c.same_key;
      if (!(trial[t].actions[static_cast<size_t>(robot)] ==
            trial[t - 1].actions[static_cast<size_t>(robot)])) {
        ++c.changed;
      }
    }
  }
  return c;
}

TEST_F(RunTrials, ActionIsHeldWhileTheDiscreteStateStays) {
  for (Behaviour b : {Behaviour::Learn, Behaviour::Explore}) {
    Team team = make_team(/*modular=*/true);
    TrialOptions opt = options(4, 5);
    opt.eps_start = opt.eps_end = 1.0;  // every decision a uniformly random action
    opt.explore_rate = 1.0;
    opt.max_hold = 100000;
    opt.passer_stops_after_pass = false;  // a passer that stops would hold "stop" legitimately
    std::vector<TrialRecord> rec;
    run_trials(*env_, team, behaviour(b, b), opt, &rec);
    for (size_t r : {passer_, shooter_}) {
      auto src = team.sources[r]->clone();
      HoldCount c = count_holds(rec, *src, *team.agents[r], static_cast<int>(r));
      EXPECT_GT(c.same_key, 20) << "too few held steps to check";
      EXPECT_EQ(c.changed, 0) << "robot " << r << " changed its action without a decision";
    }
  }
}

// protocol.h: "Robots with an agent decide at decision points: when the
// agent's discrete state changes or max_hold steps have passed" -- for every
// behaviour that decides (Learn, Explore, Greedy), not only for learners.
TEST_F(RunTrials, MaxHoldForcesADecisionForEveryDecidingBehaviour) {
  for (Behaviour b : {Behaviour::Learn, Behaviour::Explore, Behaviour::Greedy}) {
    Team team = make_team(/*modular=*/true);  // fresh: greedy ties are broken by chance
    TrialOptions opt = options(4, 6);
    opt.eps_start = opt.eps_end = 1.0;
    opt.explore_rate = 1.0;
    opt.max_hold = 1;  // a decision at every step: random actions differ 6 times in 7
    opt.passer_stops_after_pass = false;
    std::vector<TrialRecord> rec;
    run_trials(*env_, team, behaviour(b, b), opt, &rec);
    for (size_t r : {passer_, shooter_}) {
      auto src = team.sources[r]->clone();
      HoldCount c = count_holds(rec, *src, *team.agents[r], static_cast<int>(r));
      ASSERT_GT(c.same_key, 50) << "too few held steps to check";
      EXPECT_GT(c.changed, c.same_key / 2)
          << "behaviour " << static_cast<int>(b) << ", robot " << r << ": " << c.changed << " of "
          << c.same_key << " steps in an unchanged state re-decided with max_hold = 1";
    }
  }
}

// The step whose transition passed the ball in a recorded trial, found by
// replaying its actions from the trial's seed (the replay must reproduce the
// recorded states), or -1.
int pass_step(env::Env& env, const TrialRecord& trial, std::uint64_t seed) {
  env.reset(seed);
  for (size_t t = 0; t < trial.size(); ++t) {
    const auto& want = trial[t].state;
    for (size_t r = 0; r < want.robots.size(); ++r) {
      EXPECT_EQ(env.state().robots[r].pose.x, want.robots[r].pose.x) << "replay diverged at " << t;
    }
    if (env.step(trial[t].actions).events.pass) return static_cast<int>(t);
  }
  return -1;
}

// protocol.h: "Once the ball has been passed, passers that do not learn
// stop". Returns, for each trial with a pass, the passer's actions in the
// steps after the pass.
std::vector<std::vector<world::Action>> passer_actions_after_pass(
    env::Env& env, Team& team, Behaviour passer_b, const std::vector<Behaviour>& b_all, int trials,
    size_t passer, int back_steps = 0) {
  TrialOptions opt;
  opt.trials = trials;
  opt.run_seed = 11;
  opt.phase = 2;
  opt.eps_start = opt.eps_end = 1.0;
  opt.explore_rate = 1.0;
  opt.max_hold = 3;
  opt.passer_stops_after_pass = true;
  opt.passer_back_steps = back_steps;
  opt.pass_ends_trial = false;
  std::vector<Behaviour> b = b_all;
  b[passer] = passer_b;
  std::vector<TrialRecord> rec;
  run_trials(env, team, b, opt, &rec);
  std::vector<std::vector<world::Action>> out;
  for (size_t k = 0; k < rec.size(); ++k) {
    const int tp = pass_step(env, rec[k], trial_seed(opt.run_seed, opt.phase, static_cast<int>(k)));
    if (tp < 0) continue;
    auto& acts = out.emplace_back();
    for (size_t t = static_cast<size_t>(tp) + 1; t < rec[k].size(); ++t) {
      acts.push_back(rec[k][t].actions[passer]);
    }
  }
  return out;
}

// Over the trials with a pass: the passer's steps after the pass, and how
// many of them moved.
std::pair<int, int> passer_moves_after_pass(env::Env& env, Team& team, Behaviour passer_b,
                                            const std::vector<Behaviour>& b_all, int trials,
                                            size_t passer) {
  int after = 0, moved = 0;
  for (const auto& acts : passer_actions_after_pass(env, team, passer_b, b_all, trials, passer)) {
    for (const world::Action& a : acts) {
      ++after;
      moved += a == world::kActions[0] ? 0 : 1;
    }
  }
  return {after, moved};
}

TEST_F(RunTrials, PasserThatDoesNotLearnStopsAfterItsPass) {
  Team team = make_team(/*modular=*/true);
  auto [after, moved] =
      passer_moves_after_pass(*env_, team, Behaviour::Explore,
                              behaviour(Behaviour::Explore, Behaviour::Still), 40, passer_);
  ASSERT_GT(after, 0) << "no pass in 40 trials: nothing checked";
  EXPECT_EQ(moved, 0) << "the passer moved after its pass";
}

// real_passer_after_pass = "back": the passer drives straight backwards for the
// first passer_back_steps steps after the pass's step, then stands still.
TEST_F(RunTrials, APasserBacksOutOfTheWayThenStops) {
  Team team = make_team(/*modular=*/true);
  const int back = 5;
  const auto trials =
      passer_actions_after_pass(*env_, team, Behaviour::Explore,
                                behaviour(Behaviour::Explore, Behaviour::Still), 40, passer_, back);
  int checked = 0;
  for (const auto& acts : trials) {
    for (size_t t = 0; t < acts.size(); ++t) {
      const world::Action want = world::kActions[t < back ? 4 : 0];
      EXPECT_EQ(acts[t], want) << "step " << t << " after the pass";
    }
    checked += acts.size() > static_cast<size_t>(back) ? 1 : 0;
  }
  ASSERT_GT(checked, 0) << "no trial ran on past the backing out: nothing checked";
  // The options of a config that asks for it, in the real world only.
  toml::table root = testing::tiny_table();
  root["schedule"].as_table()->insert_or_assign("real_passer_after_pass", "back");
  const ExperimentConfig cfg = experiment_config_from_toml(root, "tiny.toml");
  const TrialOptions real = base_trial_options(cfg, 1, /*real=*/true);
  EXPECT_TRUE(real.passer_stops_after_pass);
  EXPECT_EQ(real.passer_back_steps, ScheduleConfig::passer_back_steps);
  EXPECT_EQ(base_trial_options(cfg, 1).passer_back_steps, 0);
}

TEST_F(RunTrials, LearningPasserKeepsActingAfterAPass) {
  Team team = make_team(/*modular=*/true);
  auto [after, moved] = passer_moves_after_pass(
      *env_, team, Behaviour::Learn, behaviour(Behaviour::Learn, Behaviour::Still), 40, passer_);
  ASSERT_GT(after, 20) << "too few steps after a pass in 40 trials: nothing checked";
  EXPECT_GT(moved, after / 2) << "a learning passer (random actions) stopped after the pass: "
                              << moved << " of " << after << " steps moved";
}

TEST(TrialSeed, IsAPureFunctionOfItsInputs) {
  EXPECT_EQ(trial_seed(1, 2, 3), trial_seed(1, 2, 3));
  EXPECT_EQ(trial_seed(123456789, 24, 0), trial_seed(123456789, 24, 0));
  EXPECT_NE(trial_seed(1, 2, 3), trial_seed(1, 3, 3));  // phase
  EXPECT_NE(trial_seed(1, 2, 3), trial_seed(1, 2, 4));  // index
  EXPECT_NE(trial_seed(1, 2, 3), trial_seed(2, 2, 3));  // run seed
  EXPECT_NE(trial_seed(1, 2, 3), trial_seed(1, 3, 2));  // not symmetric in phase and index
}

TEST(TrialSeed, NoCollisionsAcrossThePhasesOfARun) {
  std::set<std::uint64_t> seen;
  const int phases[] = {1, 2, 3, 4, 12, 13, 21, 22, 23, 24};
  for (std::uint64_t run : {1ULL, 2ULL}) {
    for (int p : phases) {
      for (int i = 0; i < 2000; ++i) seen.insert(trial_seed(run, p, i));
    }
  }
  EXPECT_EQ(seen.size(), 2u * 10u * 2000u);
}

}  // namespace
}  // namespace cvarl::experiment
