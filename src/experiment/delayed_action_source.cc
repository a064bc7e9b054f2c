#include "cvarl/experiment/delayed_action_source.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace cvarl::experiment {

namespace {

class DelayedActionSource final : public StateSource {
 public:
  DelayedActionSource(std::unique_ptr<StateSource> inner, int steps, bool look_ahead)
      : inner_(std::move(inner)), pending_(static_cast<size_t>(steps)), look_ahead_(look_ahead) {}
  DelayedActionSource(const DelayedActionSource& o)
      : inner_(o.inner_->clone()),
        pending_(o.pending_),
        head_(o.head_),
        look_ahead_(o.look_ahead_) {}

  void reset() override {
    inner_->reset();
    std::fill(pending_.begin(), pending_.end(), world::Action{});
    head_ = 0;
  }
  void observe(const world::Observation& obs, const world::WorldState& ws) override {
    inner_->observe(obs, ws);
    if (!look_ahead_) return;
    ordered_.clear();  // the pending commands, oldest (acting now) first
    for (size_t k = 0; k < pending_.size(); ++k) {
      ordered_.push_back(pending_[(head_ + k) % pending_.size()]);
    }
    inner_->look_ahead(ordered_);
  }
  void commit(const world::Action& a) override {
    inner_->commit(pending_[head_]);  // chosen pending_.size() commits ago
    pending_[head_] = a;
    head_ = (head_ + 1) % pending_.size();
  }
  const Eigen::VectorXd& state() const override { return inner_->state(); }
  const std::vector<Segment>& segments() const override { return inner_->segments(); }
  std::unique_ptr<StateSource> clone() const override {
    return std::make_unique<DelayedActionSource>(*this);
  }

 private:
  std::unique_ptr<StateSource> inner_;
  std::vector<world::Action> pending_;  // ring of the commands not yet acting
  size_t head_ = 0;                     // the oldest
  bool look_ahead_ = false;
  std::vector<world::Action> ordered_;  // observe's scratch
};

}  // namespace

std::unique_ptr<StateSource> with_action_delay(std::unique_ptr<StateSource> inner, int steps,
                                               bool look_ahead) {
  if (steps <= 0) return inner;
  return std::make_unique<DelayedActionSource>(std::move(inner), steps, look_ahead);
}

}  // namespace cvarl::experiment
