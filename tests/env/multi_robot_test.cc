// Worlds of 1 to 6 robots (world/scenes.h) in the simulation environment,
// the goalkeeper's role in the referee, and the scripted keeper
// (env/keeper_policy.h).
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/env/keeper_policy.h"
#include "cvarl/env/random_policy.h"
#include "cvarl/env/referee.h"
#include "cvarl/env/simulation_env.h"
#include "cvarl/world/goal_geometry.h"
#include "cvarl/world/scenes.h"
#include "cvarl/world/spec_toml.h"
#include "cvarl/world/trajectory_hash.h"

namespace cvarl::env {
namespace {

using world::Role;

std::uint64_t play(const world::WorldSpec& spec, std::uint64_t seed, int steps,
                   int* targets_seen = nullptr) {
  Env env = make_simulation_env(spec);
  RandomHoldPolicy policy(env.num_robots(), seed);
  const KeeperPolicy keeper(spec);
  std::vector<world::Action> actions(static_cast<size_t>(env.num_robots()));
  world::TrajectoryHash hash;
  const StepResult* r = &env.reset(seed);
  for (int t = 0; t < steps; ++t) {
    policy.act(actions);
    keeper.act_goalkeepers(env.state(), actions);
    r = &env.step(actions);
    hash.add(env.state());
    if (targets_seen != nullptr) {
      for (const auto& o : r->obs)
        for (const auto& f : o.targets) *targets_seen += f.visible ? 1 : 0;
    }
    if (r->terminated || r->truncated) r = &env.reset(seed + static_cast<unsigned>(t));
  }
  return hash.value();
}

TEST(MultiRobot, EveryCountFromOneToSixRunsWithEveryRobotsView) {
  for (int n = 1; n <= world::kMaxSceneRobots; ++n) {
    SCOPED_TRACE("robots " + std::to_string(n));
    const world::WorldSpec spec = world::world_spec_with_robots(n);
    ASSERT_EQ(static_cast<int>(spec.robots.size()), n);
    EXPECT_NO_THROW(world::validate_world_spec(spec, "scene"));
    Env env = make_simulation_env(spec);
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const StepResult& r = env.reset(seed);
      ASSERT_EQ(static_cast<int>(r.obs.size()), n);
      for (const auto& o : r.obs) EXPECT_EQ(static_cast<int>(o.targets.size()), 1 + n);
      // Start regions of their own: nobody starts touching another robot.
      EXPECT_FALSE(env.state().contacts.robot_robot) << "seed " << seed;
    }
    int seen = 0;
    const std::uint64_t a = play(spec, 7, 600, &seen);
    EXPECT_GT(seen, 0) << "no robot ever saw a target";
    EXPECT_EQ(a, play(spec, 7, 600));  // the same seed, the same trajectory
    EXPECT_NE(a, play(spec, 8, 600));
  }
}

TEST(MultiRobot, SevenRobotsOrNoneAreRefusedByName) {
  toml::table root = toml::parse(R"(
[world]
[[world.robots]]
name = "a"
role = "goalkeeper"
start = { x = 1.7, y = 0.0, theta = 1.5 }
)");
  EXPECT_NO_THROW(world::world_spec_from_toml(root, "one.toml"));
  toml::array* robots = root["world"]["robots"].as_array();
  const toml::table one = *robots->get(0)->as_table();
  for (int k = 1; k < 7; ++k) {
    toml::table r = one;
    std::string name = "r";
    name += std::to_string(k);  // (gcc 12 warns falsely on "r" + std::string)
    r.insert_or_assign("name", name);
    robots->push_back(r);
  }
  try {
    world::world_spec_from_toml(root, "seven.toml");
    FAIL() << "seven robots accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seven.toml: world.robots: at most 6"), std::string::npos)
        << e.what();
  }
  toml::table bad = toml::parse("[world]\n[[world.robots]]\nname = \"a\"\nrole = \"keeper\"\n");
  try {
    world::world_spec_from_toml(bad, "bad.toml");
    FAIL() << "role keeper accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"passer\", \"shooter\" or \"goalkeeper\""),
              std::string::npos)
        << e.what();
  }
}

// A goal is the shooters' reward and the goalkeeper's loss.
TEST(MultiRobot, AGoalCostsTheGoalkeeperWhatTheShooterGains) {
  const world::WorldSpec spec = world::world_spec_with_robots(3);
  Referee ref(spec);
  world::WorldState s;
  s.robots.resize(3);
  s.robots[0].pose = {-1.5, 1.0, 0.0};
  s.robots[1].pose = {-1.5, -1.0, 0.0};
  s.robots[2].pose = {1.7, 1.0, 1.57};
  s.ball = {0.0, 0.0, 0.0, 0.0};
  ref.reset(s);
  std::vector<RobotReward> r(3);
  EXPECT_FALSE(ref.judge(s, r).events.goal);
  s.ball.x = 0.5 * spec.field.length + 0.05;  // in the mouth
  r.assign(3, {});
  const Judgement j = ref.judge(s, r);
  ASSERT_TRUE(j.events.goal);
  EXPECT_DOUBLE_EQ(r[1].task, spec.rewards.goal);
  EXPECT_DOUBLE_EQ(r[2].task, -spec.rewards.goal);
  EXPECT_DOUBLE_EQ(r[0].task, 0.0);
}

// The scripted keeper, the others standing: it drives along its line to the
// mouth's point nearest the ball and stays on the line; at top speed 0 it
// does not move.
TEST(MultiRobot, TheScriptedKeeperGuardsTheMouthOppositeTheBall) {
  for (double speed : {0.5, 0.25, 0.0}) {
    SCOPED_TRACE("keeper top speed " + std::to_string(speed));
    world::WorldSpec spec = world::world_spec_with_robots(3);
    spec.robots[2].top_speed = speed;
    Env env = make_simulation_env(spec);
    const KeeperPolicy keeper(spec);
    const double line = world::keeper_line_x(spec);
    const double reach = 0.5 * spec.goal.width - 0.5 * spec.robots[2].length;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      env.reset(seed);
      const world::Pose start = env.state().robots[2].pose;
      std::vector<world::Action> actions(3);
      for (int t = 0; t < 60; ++t) {  // 6 s
        actions.assign(3, world::kActions[0]);
        keeper.act_goalkeepers(env.state(), actions);
        env.step(actions);
      }
      const world::Pose& p = env.state().robots[2].pose;
      const double target = std::clamp(env.state().ball.y, -reach, reach);
      if (speed == 0.0) {
        EXPECT_DOUBLE_EQ(p.x, start.x);
        EXPECT_DOUBLE_EQ(p.y, start.y);
        continue;
      }
      EXPECT_NEAR(p.y, target, 0.06) << "seed " << seed;
      EXPECT_NEAR(p.x, line, 0.1) << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace cvarl::env
