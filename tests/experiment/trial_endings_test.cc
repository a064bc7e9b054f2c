// How a trial ended (experiment/rollout.h): accumulate's bookkeeping of the
// ball out, the ball outside the walls and a shooter's touch after the pass;
// the order of precedence of the endings; and summarise's counts, which
// agree with the evaluation's own on real trials.
#include <gtest/gtest.h>

#include <vector>

#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/rollout.h"
#include "cvarl/experiment/sim_env.h"
#include "cvarl/experiment/state_source.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

using world::Role;

class TrialEndings : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_ = experiment_config_from_toml(testing::tiny_table(), "tiny.toml");
    passer_ = cfg_.world.robot_index(Role::Passer);
    shooter_ = cfg_.world.robot_index(Role::Shooter);
    state_.robots.resize(cfg_.world.robots.size());
  }

  // One step in which `toucher` (-1: nobody) touched the ball.
  void step(TrialOutcome& o, int toucher, bool pass = false, bool collision = false) {
    state_.contacts.ball_touched_by = toucher;
    env::StepResult r;
    r.events.pass = pass;
    r.events.collision = collision;
    accumulate(o, r, cfg_.world, state_);
  }

  ExperimentConfig cfg_;
  world::WorldState state_;
  int passer_ = 0, shooter_ = 1;
};

TEST_F(TrialEndings, OnlyAShooterTouchAfterThePassStepCounts) {
  TrialOutcome o;
  step(o, shooter_);                 // before any pass: not a touch after the pass
  step(o, shooter_, /*pass=*/true);  // the pass itself arrives by the shooter's touch
  EXPECT_TRUE(o.pass);
  EXPECT_FALSE(o.touched_after_pass);
  step(o, passer_);  // the passer's touch is not the shooter's
  step(o, -1);
  EXPECT_FALSE(o.touched_after_pass);
  EXPECT_EQ(ending(o), Ending::UntouchedAfterPass);
  step(o, shooter_);
  EXPECT_TRUE(o.touched_after_pass);
  EXPECT_EQ(ending(o), Ending::TouchedNoGoal);
  EXPECT_EQ(o.steps, 5);
}

// A collision counts after the pass from the step after the pass's on; one
// before it, or in the step of the pass, counts as a collision only.
TEST_F(TrialEndings, ACollisionAfterThePassStepCountsAsOneAfterThePass) {
  TrialOutcome before;
  step(before, -1, false, /*collision=*/true);
  step(before, -1, /*pass=*/true);
  step(before, -1);
  EXPECT_TRUE(before.collision);
  EXPECT_FALSE(before.collision_after_pass);
  TrialOutcome at_pass;
  step(at_pass, -1, /*pass=*/true, /*collision=*/true);
  EXPECT_TRUE(at_pass.collision);
  EXPECT_FALSE(at_pass.collision_after_pass);
  TrialOutcome after;
  step(after, -1, /*pass=*/true);
  step(after, -1);
  EXPECT_FALSE(after.collision_after_pass);
  step(after, -1, false, /*collision=*/true);
  EXPECT_TRUE(after.collision);
  EXPECT_TRUE(after.collision_after_pass);
  TrialOutcome none;
  step(none, -1, /*pass=*/true);
  const Evaluation e = summarise({before, at_pass, after, none});
  EXPECT_EQ(e.collisions, 3);
  EXPECT_EQ(e.collisions_after_pass, 1);
}

// The ball's steps within kBallWallMargin of one wall line, and of two.
TEST_F(TrialEndings, TheBallsStepsAtAWallAndInACornerCount) {
  TrialOutcome o;
  const double hx = 0.5 * cfg_.world.field.length, hy = 0.5 * cfg_.world.field.width;
  state_.ball.x = 0;
  state_.ball.y = 0;
  step(o, -1);  // mid-field
  state_.ball.x = hx - kBallWallMargin + 0.01;
  step(o, -1);  // at the goal-line wall
  state_.ball.x = -(hx - kBallWallMargin + 0.01);
  state_.ball.y = -(hy - 0.12);
  step(o, -1);  // in the corner behind the shooter
  state_.ball.x = 0;
  state_.ball.y = hy - kBallWallMargin - 0.01;
  step(o, -1);  // just off the side wall
  EXPECT_EQ(o.ball_wall_steps, 2);
  EXPECT_EQ(o.ball_corner_steps, 1);
  const Evaluation e = summarise({o, o});
  EXPECT_EQ(e.ball_wall_steps, 4);
  EXPECT_EQ(e.ball_corner_steps, 2);
}

TEST_F(TrialEndings, TheBallOutsideTheWallsCountsAtTheLastStep) {
  TrialOutcome o;
  state_.ball.y = 0.5 * cfg_.world.field.width + 0.02;  // over the left wall
  step(o, -1);
  EXPECT_TRUE(o.ball_escaped);
  EXPECT_EQ(ending(o), Ending::BallEscaped);
  state_.ball.y = 0;  // back in (it cannot, but the last step decides)
  state_.ball.x = -0.5 * cfg_.world.field.length + 0.2;
  step(o, -1);
  EXPECT_FALSE(o.ball_escaped);
  EXPECT_EQ(ending(o), Ending::NoPass);
  state_.ball.x = -0.5 * cfg_.world.field.length - 0.01;  // behind the own goal line
  step(o, -1);
  EXPECT_TRUE(o.ball_escaped);
}

// After the pass, a shooter within kStillRadius of one spot for kStillSteps
// consecutive steps stood still; waiting before the pass, moving on, or a
// passer standing still does not count.
TEST_F(TrialEndings, AShooterStandingStillAfterThePassCountsAtTheHundredthStep) {
  TrialOutcome o;
  world::Pose& shooter = state_.robots[static_cast<size_t>(shooter_)].pose;
  shooter = {0.5, 0.2, 0.0};
  for (int k = 0; k < 2 * kStillSteps; ++k) step(o, -1);  // waiting for the pass
  EXPECT_FALSE(o.shooter_still);
  step(o, -1, /*pass=*/true);  // the first step after which the count runs
  for (int k = 1; k < kStillSteps - 1; ++k) {
    shooter.x = 0.5 + (k % 2 == 0 ? 0.02 : -0.02);  // jitter inside the radius
    step(o, -1);
  }
  EXPECT_FALSE(o.shooter_still);  // 99 steps
  step(o, -1);
  EXPECT_TRUE(o.shooter_still);

  // Leaving the spot restarts the count, also on coming back to it.
  TrialOutcome moving;
  step(moving, -1, /*pass=*/true);
  for (int k = 1; k < 3 * kStillSteps; ++k) {
    shooter.x = 0.5 + ((k / 50) % 2 == 0 ? 0.0 : 2.5 * kStillRadius);  // 50 steps here, 50 there
    step(moving, -1);
  }
  EXPECT_FALSE(moving.shooter_still);

  // The passer standing still after its pass is not the shooter.
  TrialOutcome passer;
  world::Pose& p = state_.robots[static_cast<size_t>(passer_)].pose;
  p = {-1.0, 0.0, 0.0};
  step(passer, -1, /*pass=*/true);
  for (int k = 1; k < 2 * kStillSteps; ++k) {
    shooter.x = 0.5 + 0.05 * k;  // the shooter drives on
    step(passer, -1);
  }
  EXPECT_FALSE(passer.shooter_still);

  const Evaluation e = summarise({o, moving, passer});
  EXPECT_EQ(e.shooter_still, 1);
}

TEST(TrialEnding, FollowsItsOrderOfPrecedence) {
  TrialOutcome o;
  o.pass = true;
  o.touched_after_pass = true;
  o.ball_escaped = true;
  o.ball_out = true;
  o.goal = true;
  EXPECT_EQ(ending(o), Ending::Goal);
  o.goal = false;
  EXPECT_EQ(ending(o), Ending::BallOut);
  o.ball_out = false;
  EXPECT_EQ(ending(o), Ending::BallEscaped);
  o.ball_escaped = false;
  EXPECT_EQ(ending(o), Ending::TouchedNoGoal);
  o.touched_after_pass = false;
  EXPECT_EQ(ending(o), Ending::UntouchedAfterPass);
  o.pass = false;
  o.touched_after_pass = true;  // no pass: a touch does not matter
  EXPECT_EQ(ending(o), Ending::NoPass);
  EXPECT_STREQ(ending_name(Ending::UntouchedAfterPass), "untouched_after_pass");
}

TEST_F(TrialEndings, SummariseCountsEveryTrialOnceAndAgreesWithTheGoals) {
  auto env = make_sim_env(cfg_.world);
  Team team;
  std::vector<Behaviour> b(cfg_.world.robots.size(), Behaviour::Random);
  for (size_t r = 0; r < b.size(); ++r)
    team.sources.push_back(make_raw_source(cfg_.world, static_cast<int>(r)));
  team.agents.resize(b.size());
  TrialOptions opt;
  opt.trials = 40;
  opt.run_seed = 3;
  opt.phase = 1;
  opt.hold_min = 1;
  opt.hold_max = 8;
  testing::QuietProgress quiet;
  const auto outcomes = run_trials(*env, team, b, opt, nullptr);
  const Evaluation e = summarise(outcomes);
  int sum = 0;
  for (int n : e.endings) sum += n;
  EXPECT_EQ(sum, e.trials);
  EXPECT_EQ(e.endings[static_cast<size_t>(Ending::Goal)], e.shoot_success);
  int passed_no_goal = 0, out = 0;
  for (const auto& o : outcomes) {
    passed_no_goal += o.pass && !o.goal && !o.ball_out && !o.ball_escaped;
    out += o.ball_out && !o.goal;
    // A trial that ended neither by a goal nor by the ball out ran to the limit.
    if (!o.goal && !o.ball_out) {
      EXPECT_EQ(o.steps, cfg_.world.step_limit);
    }
  }
  EXPECT_EQ(e.endings[static_cast<size_t>(Ending::UntouchedAfterPass)] +
                e.endings[static_cast<size_t>(Ending::TouchedNoGoal)],
            passed_no_goal);
  EXPECT_EQ(e.endings[static_cast<size_t>(Ending::BallOut)], out);
  // The field has walls all round: no ball out. Random robots in 40 trials
  // end in the four other ways the simulation has (the ball escapes only
  // MuJoCo's walls).
  EXPECT_EQ(out, 0);
  int kinds = 0;
  for (int n : e.endings) kinds += n > 0;
  EXPECT_GE(kinds, 4);
}

}  // namespace
}  // namespace cvarl::experiment
