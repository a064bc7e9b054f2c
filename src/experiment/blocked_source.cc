#include "cvarl/experiment/blocked_source.h"

#include <array>
#include <cmath>
#include <utility>

namespace cvarl::experiment {

namespace {

class BlockedSource final : public StateSource {
 public:
  BlockedSource(std::unique_ptr<StateSource> inner, int robot, double control_period)
      : inner_(std::move(inner)), robot_(robot), period_(control_period) {
    segments_ = inner_->segments();
    const int off = segments_.empty() ? 0 : segments_.back().offset + segments_.back().size;
    segments_.push_back({kSelfTarget, off, 1, -1});
    state_ = Eigen::VectorXd::Zero(off + 1);
  }
  BlockedSource(const BlockedSource& o)
      : inner_(o.inner_->clone()),
        robot_(o.robot_),
        period_(o.period_),
        segments_(o.segments_),
        state_(o.state_),
        drive_(o.drive_),
        blocked_(o.blocked_),
        travelled_(o.travelled_) {}

  void reset() override {
    inner_->reset();
    drive_.fill(0);
    blocked_ = false;
    travelled_ = 0.0;
    state_.setZero();
  }
  void observe(const world::Observation& obs, const world::WorldState& ws) override {
    inner_->observe(obs, ws);
    const Eigen::VectorXd& s = inner_->state();
    state_.head(s.size()) = s;
    if (blocked_now(ws)) {
      blocked_ = true;
      travelled_ = 0.0;
    } else if (blocked_) {
      travelled_ += std::abs(ws.robots[static_cast<size_t>(robot_)].speed) * period_;
      if (travelled_ >= kFreeDistance) blocked_ = false;
    }
    state_[s.size()] = blocked_ ? 1.0 : 0.0;
  }
  void look_ahead(const std::vector<world::Action>& pending) override {
    inner_->look_ahead(pending);
    const Eigen::VectorXd& s = inner_->state();
    state_.head(s.size()) = s;
  }
  void commit(const world::Action& a) override {
    inner_->commit(a);
    for (size_t k = drive_.size() - 1; k > 0; --k) drive_[k] = drive_[k - 1];
    drive_[0] = a.v;
  }
  const Eigen::VectorXd& state() const override { return state_; }
  const std::vector<Segment>& segments() const override { return segments_; }
  std::unique_ptr<StateSource> clone() const override {
    return std::make_unique<BlockedSource>(*this);
  }

 private:
  bool blocked_now(const world::WorldState& ws) const {
    const int v = drive_[0];  // 0 (stop) also before the first kBlockedPeriods commands
    if (v == 0) return false;
    for (int d : drive_) {
      if (d != v) return false;
    }
    return v * ws.robots[static_cast<size_t>(robot_)].speed < kBlockedSpeed;
  }

  std::unique_ptr<StateSource> inner_;
  int robot_;
  double period_;
  std::vector<Segment> segments_;
  Eigen::VectorXd state_;
  std::array<int, kBlockedPeriods> drive_{};  // v of the last actions, newest first
  bool blocked_ = false;
  double travelled_ = 0.0;  // m, since the robot was last blocked
};

}  // namespace

std::unique_ptr<StateSource> with_blocked_entry(std::unique_ptr<StateSource> inner, int robot,
                                                double control_period) {
  return std::make_unique<BlockedSource>(std::move(inner), robot, control_period);
}

}  // namespace cvarl::experiment
