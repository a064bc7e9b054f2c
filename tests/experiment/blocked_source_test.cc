// The blocked entry (experiment/blocked_source.h): when it is 1, that the
// inner state passes through unchanged, and that a robot stalled at a
// simulated wall is blocked while one sliding along a wall is not.
#include "cvarl/experiment/blocked_source.h"

#include <gtest/gtest.h>

#include <vector>

#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/spec_toml.h"

namespace cvarl::experiment {
namespace {

// A camera state that never changes: two entries, one segment.
class FixedSource final : public StateSource {
 public:
  FixedSource() : state_(Eigen::Vector2d(0.25, 1.0)) {}
  void reset() override {}
  void observe(const world::Observation&, const world::WorldState&) override {}
  void commit(const world::Action&) override {}
  const Eigen::VectorXd& state() const override { return state_; }
  const std::vector<Segment>& segments() const override { return segs_; }
  std::unique_ptr<StateSource> clone() const override {
    return std::make_unique<FixedSource>(*this);
  }

 private:
  Eigen::VectorXd state_;
  std::vector<Segment> segs_ = {{"ball", 0, 2, 1}};
};

world::WorldState moving_at(double speed) {
  world::WorldState ws;
  ws.robots.resize(2);
  ws.robots[1].speed = speed;
  return ws;
}

// Robot 1 observes `speed` after having committed `commands` (v values,
// oldest first); its blocked entry.
double entry_after(const std::vector<int>& commands, double speed) {
  auto src = with_blocked_entry(std::make_unique<FixedSource>(), 1, 0.1);
  for (int v : commands) {
    src->observe({}, moving_at(0.5));
    src->commit({v, 0});
  }
  src->observe({}, moving_at(speed));
  return src->state()[2];
}

TEST(BlockedEntry, AddsOneSelfSegmentAfterTheCameraState) {
  auto src = with_blocked_entry(std::make_unique<FixedSource>(), 1, 0.1);
  ASSERT_EQ(src->segments().size(), 2u);
  const Segment& self = src->segments()[1];
  EXPECT_EQ(self.target, kSelfTarget);
  EXPECT_EQ(self.offset, 2);
  EXPECT_EQ(self.size, 1);
  EXPECT_EQ(self.visibility, -1);
  src->observe({}, moving_at(0.0));
  ASSERT_EQ(src->state().size(), 3);
  EXPECT_EQ(src->state()[0], 0.25);
  EXPECT_EQ(src->state()[1], 1.0);
}

TEST(BlockedEntry, IsOneWhileTheLastCommandsDriveOneWayAndTheRobotDoesNotMoveThatWay) {
  // Three forward commands and no forward motion: blocked, also when the
  // robot is pushed backwards.
  EXPECT_EQ(entry_after({1, 1, 1}, 0.0), 1.0);
  EXPECT_EQ(entry_after({1, 1, 1}, kBlockedSpeed - 0.001), 1.0);
  EXPECT_EQ(entry_after({1, 1, 1}, -0.2), 1.0);
  EXPECT_EQ(entry_after({-1, -1, -1}, -0.01), 1.0);
  // Moving the commanded way, fast enough: not blocked.
  EXPECT_EQ(entry_after({1, 1, 1}, kBlockedSpeed + 0.001), 0.0);
  EXPECT_EQ(entry_after({-1, -1, -1}, -0.3), 0.0);
  // Too few commands, a command that changed the way, a stop: not blocked
  // (a robot starting from rest, or one reversing, is slow for a while).
  EXPECT_EQ(entry_after({1, 1}, 0.0), 0.0);
  EXPECT_EQ(entry_after({-1, 1, 1}, 0.0), 0.0);
  EXPECT_EQ(entry_after({1, 1, 1, 0}, 0.0), 0.0);
  EXPECT_EQ(entry_after({1, 1, -1, -1, -1}, 0.0), 1.0);
  // Each robot reads its own speed: robot 0 drives on while robot 1 stands.
  auto src = with_blocked_entry(std::make_unique<FixedSource>(), 0, 0.1);
  for (int k = 0; k < 3; ++k) src->commit({1, 0});
  world::WorldState ws = moving_at(0.0);
  ws.robots[0].speed = 0.5;
  src->observe({}, ws);
  EXPECT_EQ(src->state()[2], 0.0);
  ws.robots[0].speed = 0.0;
  src->observe({}, ws);
  EXPECT_EQ(src->state()[2], 1.0);
}

// After a blockage the entry stays 1, standing still as long as it likes,
// until the robot has travelled kFreeDistance (0.1 m) by its own odometry.
TEST(BlockedEntry, StaysOneUntilTheRobotHasTravelledClear) {
  auto src = with_blocked_entry(std::make_unique<FixedSource>(), 1, 0.1);
  for (int k = 0; k < 3; ++k) {
    src->observe({}, moving_at(0.5));
    src->commit({1, 0});
  }
  src->observe({}, moving_at(0.0));  // blocked
  ASSERT_EQ(src->state()[2], 1.0);
  for (int k = 0; k < 20; ++k) {  // it stops: still blocked
    src->commit({0, 0});
    src->observe({}, moving_at(0.0));
    EXPECT_EQ(src->state()[2], 1.0) << k;
  }
  // It backs off at 0.3 m/s: 0.03 m per period, free after the fourth.
  for (int k = 1; k <= 3; ++k) {
    src->commit({-1, 0});
    src->observe({}, moving_at(-0.3));
    EXPECT_EQ(src->state()[2], 1.0) << k;
  }
  src->commit({-1, 0});
  src->observe({}, moving_at(-0.3));
  EXPECT_EQ(src->state()[2], 0.0);
  // Blocked again after 3 more periods driving: the odometry starts over.
  for (int k = 0; k < 3; ++k) {
    src->commit({1, 0});
    src->observe({}, moving_at(0.3));
  }
  EXPECT_EQ(src->state()[2], 0.0);
  src->observe({}, moving_at(0.0));
  EXPECT_EQ(src->state()[2], 1.0);
  src->commit({-1, 0});
  src->observe({}, moving_at(-0.3));
  EXPECT_EQ(src->state()[2], 1.0);  // 0.03 m: not yet free
}

TEST(BlockedEntry, ResetForgetsTheCommandsAndACloneKeepsThem) {
  auto src = with_blocked_entry(std::make_unique<FixedSource>(), 1, 0.1);
  for (int k = 0; k < 3; ++k) src->commit({1, 0});
  auto copy = src->clone();
  src->reset();
  src->observe({}, moving_at(0.0));
  EXPECT_EQ(src->state()[2], 0.0);
  copy->observe({}, moving_at(0.0));
  EXPECT_EQ(copy->state()[2], 1.0);
  // ... and the blockage: blocked, then reset, is not blocked.
  copy->reset();
  copy->observe({}, moving_at(0.0));
  EXPECT_EQ(copy->state()[2], 0.0);
}

// Robot 0 of the default world drives straight at heading theta from (0,
// 1.0) into the wall y = +1.5 for 30 periods; its blocked entries.
std::vector<double> entries_driving_at_wall(double theta, double stall_angle) {
  world::WorldSpec spec = world::default_world_spec();
  spec.field.wall_stall_angle = stall_angle;
  world::KinematicPhysics physics(spec);
  world::WorldState s;
  s.robots.resize(spec.robots.size());
  s.robots[0].pose = {0.0, 1.0, theta};
  s.robots[1].pose = {-1.5, -1.0, 0.0};
  s.ball = {1.7, -1.3, 0, 0};
  physics.reset(s, 0);
  auto src = with_blocked_entry(std::make_unique<FixedSource>(), 0, spec.control_period);
  const std::vector<world::Action> act = {{1, 0}, {0, 0}};
  std::vector<double> out;
  for (int k = 0; k < 30; ++k) {
    src->observe({}, physics.state());
    out.push_back(src->state()[2]);
    src->commit(act[0]);
    physics.step(act);
  }
  return out;
}

TEST(BlockedEntry, ARobotStalledAtASimulatedWallIsBlockedAndOneSlidingAlongItIsNot) {
  const double stall = M_PI / 4;  // [world.field] wall_stall_angle as measured against MuJoCo
  // Steep (0.37 rad from the wall's normal): it reaches the wall within a
  // second and stays blocked there to the end.
  const std::vector<double> steep = entries_driving_at_wall(1.2, stall);
  int first = -1;
  for (size_t k = 0; k < steep.size(); ++k) {
    if (steep[k] == 1.0 && first < 0) first = static_cast<int>(k);
  }
  ASSERT_GE(first, kBlockedPeriods);
  EXPECT_LT(first, 15);
  for (size_t k = static_cast<size_t>(first); k < steep.size(); ++k) EXPECT_EQ(steep[k], 1.0) << k;
  // Shallow (1.07 rad from it), or with the walls that never stall: it
  // slides along the wall and is never blocked.
  for (const auto& free :
       {entries_driving_at_wall(0.5, stall), entries_driving_at_wall(1.2, 0.0)}) {
    for (size_t k = 0; k < free.size(); ++k) EXPECT_EQ(free[k], 0.0) << k;
  }
}

}  // namespace
}  // namespace cvarl::experiment
