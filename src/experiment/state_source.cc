#include "cvarl/experiment/state_source.h"

#include <cmath>
#include <span>

#include "cvarl/core/error.h"

namespace cvarl::experiment {

namespace {

constexpr int kBall = 0;
constexpr int kGoal = 1;

// Maps an observation target index to the robot index it shows.
int observed_robot(int robot, int target_index) {
  int k = target_index - 2;  // other robots in ascending index, skipping `robot`
  return k < robot ? k : k + 1;
}

std::vector<Segment> layout(const world::WorldSpec& spec, int robot,
                            const std::vector<int>& targets, const std::vector<int>& sizes) {
  std::vector<Segment> segs;
  int off = 0;
  for (size_t i = 0; i < targets.size(); ++i) {
    segs.push_back({target_name(spec, robot, targets[i]), off, sizes[i], -1});
    off += sizes[i];
  }
  return segs;
}

int total_size(const std::vector<Segment>& segs) {
  return segs.empty() ? 0 : segs.back().offset + segs.back().size;
}

class CvaSource final : public StateSource {
 public:
  CvaSource(const world::WorldSpec& spec, int robot, const std::vector<sysid::Model>& models,
            int axes)
      : targets_(modelled_targets(spec, robot)), models_(models) {
    if (models_.size() != targets_.size()) {
      throw InputError("cva state: expected one model per modelled target");
    }
    std::vector<int> sizes;
    for (const auto& m : models_) {
      estimators_.emplace_back(m);
      axes_.push_back(std::min(axes, m.n));
      sizes.push_back(axes_.back() + 1);
    }
    segments_ = layout(spec, robot, targets_, sizes);
    for (auto& seg : segments_) seg.visibility = seg.offset + seg.size - 1;
    state_ = Eigen::VectorXd::Zero(total_size(segments_));
    u_ = Eigen::VectorXd::Zero(2);
  }
  void reset() override {
    for (auto& e : estimators_) e.reset();
    state_.setZero();
  }
  void observe(const world::Observation& obs, const world::WorldState&) override {
    for (size_t i = 0; i < targets_.size(); ++i) {
      const world::Features& f = obs.targets[static_cast<size_t>(targets_[i])];
      const Eigen::VectorXd* s = nullptr;
      if (f.visible) {
        Eigen::Map<const Eigen::VectorXd> y(f.v.data(), f.size());
        s = &estimators_[i].observe(y);
      } else {
        // Out of view: the model's own prediction stands in (innovation 0).
        const sysid::Model& m = models_[i];
        y_fill_ = m.C * estimators_[i].state() + m.y_mean;
        s = &estimators_[i].observe(y_fill_);
      }
      write_segment(i, *s);
      state_[segments_[i].visibility] = f.visible ? 1.0 : 0.0;
    }
  }
  void look_ahead(const std::vector<world::Action>& pending) override {
    if (pending.empty()) return;
    ahead_u_.resize(pending.size());
    for (size_t k = 0; k < pending.size(); ++k) {
      ahead_u_[k].resize(2);
      ahead_u_[k] << pending[k].v, pending[k].phi;
    }
    for (size_t i = 0; i < targets_.size(); ++i) write_segment(i, estimators_[i].ahead(ahead_u_));
  }
  void commit(const world::Action& a) override {
    u_ << a.v, a.phi;
    for (auto& e : estimators_) e.commit(u_);
  }
  const Eigen::VectorXd& state() const override { return state_; }
  const std::vector<Segment>& segments() const override { return segments_; }
  std::unique_ptr<StateSource> clone() const override { return std::make_unique<CvaSource>(*this); }

 private:
  // Target i's leading axes from its decision state s.
  void write_segment(size_t i, const Eigen::VectorXd& s) {
    state_.segment(segments_[i].offset, axes_[i]) = s.head(axes_[i]);
  }

  std::vector<int> targets_;
  std::vector<sysid::Model> models_;
  std::vector<sysid::OnlineEstimator> estimators_;
  std::vector<int> axes_;
  std::vector<Segment> segments_;
  Eigen::VectorXd state_;
  Eigen::VectorXd u_;
  Eigen::VectorXd y_fill_;
  std::vector<Eigen::VectorXd> ahead_u_;  // look_ahead's commands as model inputs
};

}  // namespace

namespace {

// The few raw features per target that carry most of the task information
// (static arrays: RawSource::observe reads them every step).
std::span<const int> raw_picks(world::TargetKind k) {
  static constexpr int kBallPicks[] = {0, 1, 3};  // cx, cy, h
  static constexpr int kGoalPicks[] = {8, 10};    // centroid x, area
  static constexpr int kRobotPicks[] = {0, 2};    // cx, w
  switch (k) {
    case world::TargetKind::Ball:
      return kBallPicks;
    case world::TargetKind::Goal:
      return kGoalPicks;
    case world::TargetKind::Robot:
      return kRobotPicks;
  }
  return {};
}

world::TargetKind kind_of(int target_index) {
  return target_index == kBall   ? world::TargetKind::Ball
         : target_index == kGoal ? world::TargetKind::Goal
                                 : world::TargetKind::Robot;
}

class RawSource : public StateSource {
 public:
  RawSource(const world::WorldSpec& spec, int robot) : targets_(modelled_targets(spec, robot)) {
    std::vector<int> sizes;
    for (int t : targets_) sizes.push_back(static_cast<int>(raw_picks(kind_of(t)).size()) + 1);
    segments_ = layout(spec, robot, targets_, sizes);
    for (auto& seg : segments_) seg.visibility = seg.offset + seg.size - 1;
    state_ = Eigen::VectorXd::Zero(total_size(segments_));
  }
  void reset() override { state_.setZero(); }
  void observe(const world::Observation& obs, const world::WorldState&) override {
    for (size_t i = 0; i < targets_.size(); ++i) {
      const world::Features& f = obs.targets[static_cast<size_t>(targets_[i])];
      const std::span<const int> picks = raw_picks(f.kind);
      int off = segments_[i].offset;
      for (size_t j = 0; j < picks.size(); ++j)
        state_[off + static_cast<int>(j)] = f.v[static_cast<size_t>(picks[j])];
      state_[off + static_cast<int>(picks.size())] = f.visible ? 1.0 : 0.0;
    }
  }
  void commit(const world::Action&) override {}
  const Eigen::VectorXd& state() const override { return state_; }
  const std::vector<Segment>& segments() const override { return segments_; }
  std::unique_ptr<StateSource> clone() const override { return std::make_unique<RawSource>(*this); }

 protected:
  std::vector<int> targets_;
  std::vector<Segment> segments_;
  Eigen::VectorXd state_;
};

// Window-Q: per target the raw entries now and `window - 1` steps back,
// then (in the last segment's tail) the previous action.
class WindowSource final : public StateSource {
 public:
  WindowSource(const world::WorldSpec& spec, int robot, int window)
      : raw_(spec, robot), window_(window) {
    const auto& rs = raw_.segments();
    std::vector<int> targets = modelled_targets(spec, robot);
    std::vector<int> sizes;
    for (size_t i = 0; i < rs.size(); ++i) sizes.push_back(rs[i].size * window_);
    sizes.back() += 2;  // last action (v, phi) rides with the last target
    segments_ = layout(spec, robot, targets, sizes);
    for (size_t i = 0; i < rs.size(); ++i) {
      segments_[i].visibility = segments_[i].offset + rs[i].size - 1;  // the newest copy's
    }
    state_ = Eigen::VectorXd::Zero(total_size(segments_));
    history_.assign(static_cast<size_t>(window_), Eigen::VectorXd::Zero(raw_.state().size()));
  }
  void reset() override {
    raw_.reset();
    for (auto& h : history_) h.setZero();
    last_.setZero();
    state_.setZero();
  }
  void observe(const world::Observation& obs, const world::WorldState& ws) override {
    raw_.observe(obs, ws);
    for (int k = window_ - 1; k > 0; --k)
      history_[static_cast<size_t>(k)] = history_[static_cast<size_t>(k - 1)];
    history_[0] = raw_.state();
    const auto& rs = raw_.segments();
    for (size_t i = 0; i < rs.size(); ++i) {
      for (int k = 0; k < window_; ++k) {
        state_.segment(segments_[i].offset + k * rs[i].size, rs[i].size) =
            history_[static_cast<size_t>(k)].segment(rs[i].offset, rs[i].size);
      }
    }
    state_.tail(2) = last_;
  }
  void commit(const world::Action& a) override { last_ << a.v, a.phi; }
  const Eigen::VectorXd& state() const override { return state_; }
  const std::vector<Segment>& segments() const override { return segments_; }
  std::unique_ptr<StateSource> clone() const override {
    return std::make_unique<WindowSource>(*this);
  }

 private:
  RawSource raw_;
  int window_;
  std::vector<Eigen::VectorXd> history_;
  Eigen::Vector2d last_ = Eigen::Vector2d::Zero();
  std::vector<Segment> segments_;
  Eigen::VectorXd state_;
};

class TrueSource final : public StateSource {
 public:
  TrueSource(const world::WorldSpec& spec, int robot)
      : spec_(spec), robot_(robot), targets_(modelled_targets(spec, robot)) {
    std::vector<int> sizes;
    for (int t : targets_) sizes.push_back(t >= 2 ? 4 : 3);
    segments_ = layout(spec, robot, targets_, sizes);
    for (auto& seg : segments_) seg.visibility = seg.offset + seg.size - 1;
    state_ = Eigen::VectorXd::Zero(total_size(segments_));
  }
  void reset() override { state_.setZero(); }
  void observe(const world::Observation& obs, const world::WorldState& ws) override {
    const world::Pose& me = ws.robots[static_cast<size_t>(robot_)].pose;
    for (size_t i = 0; i < targets_.size(); ++i) {
      int t = targets_[i];
      double tx = 0, ty = 0, rel_heading = 0;
      if (t == kBall) {
        tx = ws.ball.x;
        ty = ws.ball.y;
      } else if (t == kGoal) {
        tx = spec_.field.length / 2;
        ty = 0;
      } else {
        const world::Pose& o = ws.robots[static_cast<size_t>(observed_robot(robot_, t))].pose;
        tx = o.x;
        ty = o.y;
        rel_heading = std::remainder(o.theta - me.theta, 2 * M_PI);
      }
      double dx = tx - me.x, dy = ty - me.y;
      int off = segments_[i].offset;
      state_[off] = std::hypot(dx, dy);
      state_[off + 1] = std::remainder(std::atan2(dy, dx) - me.theta, 2 * M_PI);
      if (t >= 2) state_[off + 2] = rel_heading;
      state_[segments_[i].visibility] = obs.targets[static_cast<size_t>(t)].visible ? 1.0 : 0.0;
    }
  }
  void commit(const world::Action&) override {}
  const Eigen::VectorXd& state() const override { return state_; }
  const std::vector<Segment>& segments() const override { return segments_; }
  std::unique_ptr<StateSource> clone() const override {
    return std::make_unique<TrueSource>(*this);
  }

 private:
  world::WorldSpec spec_;
  int robot_;
  std::vector<int> targets_;
  std::vector<Segment> segments_;
  Eigen::VectorXd state_;
};

}  // namespace

std::vector<int> modelled_targets(const world::WorldSpec& spec, int robot) {
  std::vector<int> t = {kBall};
  if (spec.robots[static_cast<size_t>(robot)].role == world::Role::Shooter) t.push_back(kGoal);
  for (int k = 0; k + 1 < static_cast<int>(spec.robots.size()); ++k) t.push_back(2 + k);
  return t;
}

std::string target_name(const world::WorldSpec& spec, int robot, int target_index) {
  if (target_index == kBall) return "ball";
  if (target_index == kGoal) return "goal";
  return spec.robots[static_cast<size_t>(observed_robot(robot, target_index))].name;
}

std::unique_ptr<StateSource> make_cva_source(const world::WorldSpec& spec, int robot,
                                             const std::vector<sysid::Model>& models, int axes) {
  return std::make_unique<CvaSource>(spec, robot, models, axes);
}
std::unique_ptr<StateSource> make_raw_source(const world::WorldSpec& spec, int robot) {
  return std::make_unique<RawSource>(spec, robot);
}
std::unique_ptr<StateSource> make_window_source(const world::WorldSpec& spec, int robot,
                                                int window) {
  return std::make_unique<WindowSource>(spec, robot, window);
}
std::unique_ptr<StateSource> make_true_source(const world::WorldSpec& spec, int robot) {
  return std::make_unique<TrueSource>(spec, robot);
}

}  // namespace cvarl::experiment
