// The latency-aware estimator (experiment/delayed_action_source.h): the
// inner source is committed every action `steps` commits late, stop
// before the first, and a reset or a clone keeps the commands apart.
#include "cvarl/experiment/delayed_action_source.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace cvarl::experiment {
namespace {

std::vector<int> vs(const std::vector<world::Action>& log) {
  std::vector<int> out;
  for (const world::Action& a : log) out.push_back(a.v * 10 + a.phi);
  return out;
}

// Records the actions committed to it in a log it shares with its clones'
// owner; its state is the last committed v.
class RecordingSource final : public StateSource {
 public:
  explicit RecordingSource(std::shared_ptr<std::vector<world::Action>> log)
      : log_(std::move(log)), state_(Eigen::VectorXd::Zero(1)) {}
  void reset() override { state_[0] = 0; }
  void observe(const world::Observation&, const world::WorldState&) override {}
  void commit(const world::Action& a) override {
    log_->push_back(a);
    state_[0] = a.v;
  }
  void look_ahead(const std::vector<world::Action>& pending) override {
    looked_.push_back(vs(pending));
  }
  std::vector<std::vector<int>> looked_;  // every look_ahead's commands (v * 10 + phi)
  const Eigen::VectorXd& state() const override { return state_; }
  const std::vector<Segment>& segments() const override { return segs_; }
  std::unique_ptr<StateSource> clone() const override {
    return std::make_unique<RecordingSource>(*this);
  }

 private:
  std::shared_ptr<std::vector<world::Action>> log_;
  Eigen::VectorXd state_;
  std::vector<Segment> segs_ = {{"ball", 0, 1, -1}};
};

TEST(DelayedActions, TheInnerSourceSeesEachCommandStepsLate) {
  auto log = std::make_shared<std::vector<world::Action>>();
  auto src = with_action_delay(std::make_unique<RecordingSource>(log), 2);
  ASSERT_EQ(src->segments().size(), 1u);
  const std::vector<world::Action> commands = {{1, 0}, {1, 1}, {-1, -1}, {0, 1}, {1, -1}};
  for (const world::Action& a : commands) src->commit(a);
  // stop, stop, then the commands from the first on (v * 10 + phi).
  EXPECT_EQ(vs(*log), (std::vector<int>{0, 0, 10, 11, -11}));
  EXPECT_EQ(src->state()[0], -1.0);  // the inner state passes through
  // A clone carries the pending commands, then goes its own way.
  auto twin = src->clone();
  log->clear();
  twin->commit({0, 0});
  src->commit({1, 0});
  EXPECT_EQ(vs(*log), (std::vector<int>{1, 1}));  // {0, 1} pending in both
  // A reset forgets the pending commands: stop twice again.
  log->clear();
  src->reset();
  src->commit({1, 1});
  src->commit({1, 1});
  src->commit({1, 1});
  EXPECT_EQ(vs(*log), (std::vector<int>{0, 0, 11}));
}

// With look_ahead, every observe() hands the inner source the commands
// still pending, oldest (the one acting now) first; without it, none.
TEST(DelayedActions, LookAheadHandsTheInnerSourceThePendingCommandsOldestFirst) {
  auto log = std::make_shared<std::vector<world::Action>>();
  auto inner = std::make_unique<RecordingSource>(log);
  RecordingSource* rec = inner.get();
  auto src = with_action_delay(std::move(inner), 2, /*look_ahead=*/true);
  const world::Observation obs;
  const world::WorldState ws;
  src->observe(obs, ws);
  src->commit({1, 0});
  src->observe(obs, ws);
  src->commit({1, 1});
  src->observe(obs, ws);
  src->commit({-1, -1});
  src->observe(obs, ws);
  EXPECT_EQ(rec->looked_, (std::vector<std::vector<int>>{{0, 0}, {0, 10}, {10, 11}, {11, -11}}));
  EXPECT_EQ(vs(*log), (std::vector<int>{0, 0, 10}));  // the inner source is still fed late

  auto plain_inner = std::make_unique<RecordingSource>(log);
  RecordingSource* plain_rec = plain_inner.get();
  auto plain = with_action_delay(std::move(plain_inner), 2);
  plain->observe(obs, ws);
  plain->commit({1, 0});
  plain->observe(obs, ws);
  EXPECT_TRUE(plain_rec->looked_.empty());
}

TEST(DelayedActions, NoLatencyIsTheInnerSourceItself) {
  auto log = std::make_shared<std::vector<world::Action>>();
  auto inner = std::make_unique<RecordingSource>(log);
  const StateSource* raw = inner.get();
  auto src = with_action_delay(std::move(inner), 0);
  EXPECT_EQ(src.get(), raw);
}

}  // namespace
}  // namespace cvarl::experiment
