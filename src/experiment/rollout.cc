#include "cvarl/experiment/rollout.h"

#include <fmt/format.h>

#include <cmath>

#include "cvarl/core/progress.h"

namespace cvarl::experiment {

int action_index(const world::Action& a) {
  for (int i = 0; i < world::kNumActions; ++i) {
    if (world::kActions[static_cast<size_t>(i)] == a) return i;
  }
  return 0;
}

void accumulate(TrialOutcome& o, const env::StepResult& r, const world::WorldSpec& spec,
                const world::WorldState& state) {
  const int toucher = state.contacts.ball_touched_by;
  if (o.pass && toucher >= 0 &&
      spec.robots[static_cast<size_t>(toucher)].role == world::Role::Shooter) {
    o.touched_after_pass = true;
  }
  if (o.pass && r.events.collision) o.collision_after_pass = true;
  o.goal = o.goal || r.events.goal;
  o.pass = o.pass || r.events.pass;
  o.clean_pass = o.clean_pass || r.events.clean_pass;
  o.collision = o.collision || r.events.collision;
  o.ball_out = o.ball_out || r.events.ball_out;
  o.ball_escaped = std::abs(state.ball.x) > 0.5 * spec.field.length ||
                   std::abs(state.ball.y) > 0.5 * spec.field.width;
  const bool at_end = std::abs(state.ball.x) > 0.5 * spec.field.length - kBallWallMargin;
  const bool at_side = std::abs(state.ball.y) > 0.5 * spec.field.width - kBallWallMargin;
  o.ball_wall_steps += at_end || at_side ? 1 : 0;
  o.ball_corner_steps += at_end && at_side ? 1 : 0;
  if (o.still.size() != state.robots.size()) o.still.assign(state.robots.size(), {});
  for (size_t i = 0; i < state.robots.size(); ++i) {
    if (spec.robots[i].role == world::Role::Shooter &&
        (state.contacts.robots_at_wall & world::robot_bit(static_cast<int>(i)))) {
      o.shooter_wall_steps += 1;
      break;
    }
  }
  for (size_t i = 0; i < state.robots.size(); ++i) {
    if (!o.pass || spec.robots[i].role != world::Role::Shooter) continue;
    TrialOutcome::StillSpot& spot = o.still[i];
    const world::Pose& p = state.robots[i].pose;
    if (spot.steps > 0 && std::hypot(p.x - spot.x, p.y - spot.y) <= kStillRadius) {
      spot.steps += 1;
    } else {
      spot = {p.x, p.y, 1};
    }
    if (spot.steps >= kStillSteps) o.shooter_still = true;
  }
  o.steps += 1;
}

Ending ending(const TrialOutcome& o) {
  if (o.goal) return Ending::Goal;
  if (o.ball_out) return Ending::BallOut;
  if (o.ball_escaped) return Ending::BallEscaped;
  if (!o.pass) return Ending::NoPass;
  return o.touched_after_pass ? Ending::TouchedNoGoal : Ending::UntouchedAfterPass;
}

const char* ending_name(Ending e) {
  switch (e) {
    case Ending::Goal:
      return "goal";
    case Ending::BallOut:
      return "ball_out";
    case Ending::BallEscaped:
      return "ball_escaped";
    case Ending::NoPass:
      return "no_pass";
    case Ending::UntouchedAfterPass:
      return "untouched_after_pass";
    case Ending::TouchedNoGoal:
      return "touched_no_goal";
  }
  return "?";
}

Evaluation summarise(const std::vector<TrialOutcome>& outcomes) {
  Evaluation e;
  e.trials = static_cast<int>(outcomes.size());
  double steps = 0;
  for (const auto& o : outcomes) {
    e.shoot_success += o.goal ? 1 : 0;
    e.pass_success += o.pass ? 1 : 0;
    e.clean_pass += o.clean_pass ? 1 : 0;
    e.collisions += o.collision ? 1 : 0;
    e.endings[static_cast<size_t>(ending(o))] += 1;
    e.shooter_still += o.shooter_still ? 1 : 0;
    e.shooter_wall_steps += o.shooter_wall_steps;
    e.collisions_after_pass += o.collision_after_pass ? 1 : 0;
    e.ball_wall_steps += o.ball_wall_steps;
    e.ball_corner_steps += o.ball_corner_steps;
    steps += o.steps;
  }
  e.avg_steps = e.trials > 0 ? steps / e.trials : 0.0;
  return e;
}

RandomHoldPolicy::RandomHoldPolicy(int robots, int hold_min, int hold_max)
    : hold_min_(hold_min),
      hold_max_(hold_max),
      current_(static_cast<size_t>(robots)),
      left_(static_cast<size_t>(robots), 0) {}

void RandomHoldPolicy::reset() {
  for (auto& l : left_) l = 0;
}

void RandomHoldPolicy::act(std::mt19937_64& rng, std::vector<world::Action>& out) {
  out.resize(current_.size());
  for (size_t i = 0; i < current_.size(); ++i) {
    if (left_[i] <= 0) {
      current_[i] = world::kActions[static_cast<size_t>(uniform_int(rng, world::kNumActions))];
      left_[i] = hold_min_ + uniform_int(rng, hold_max_ - hold_min_ + 1);
    }
    --left_[i];
    out[i] = current_[i];
  }
}

void record_outcome(StepRecord& step, const env::StepResult& r) {
  step.events = r.events;
  step.terminated = r.terminated;
  step.truncated = r.truncated;
}

std::vector<TrialRecord> record_random_trials(env::Env& env, int trials, std::uint64_t seed,
                                              int hold_min, int hold_max, const char* label) {
  std::vector<TrialRecord> out;
  out.reserve(static_cast<size_t>(trials));
  RandomHoldPolicy policy(env.num_robots(), hold_min, hold_max);
  std::vector<world::Action> actions;
  Progress progress(label, trials);
  for (int k = 0; k < trials; ++k) {
    std::uint64_t s = seed + static_cast<std::uint64_t>(k);
    std::mt19937_64 rng(s ^ 0x9e3779b97f4a7c15ULL);
    policy.reset();
    const env::StepResult* r = &env.reset(s);
    TrialRecord rec;
    while (true) {
      policy.act(rng, actions);
      StepRecord& sr = rec.emplace_back();
      sr.obs = r->obs;
      sr.state = env.state();
      sr.actions = actions;
      r = &env.step(actions);
      const bool last = r->terminated || r->truncated;
      record_outcome(sr, *r);
      if (last) break;
    }
    out.push_back(std::move(rec));
    progress.update(k + 1);
  }
  progress.finish();
  return out;
}

sysid::Dataset pair_dataset(const std::vector<TrialRecord>& trials, int observer, int target_index,
                            int min_run) {
  sysid::Dataset d;
  d.input_names = {"u_v", "u_phi"};
  const size_t ob = static_cast<size_t>(observer), ti = static_cast<size_t>(target_index);
  int q = 0;
  for (const auto& trial : trials) {
    size_t t = 0;
    while (t < trial.size()) {
      while (t < trial.size() && !trial[t].obs[ob].targets[ti].visible) ++t;
      size_t start = t;
      while (t < trial.size() && trial[t].obs[ob].targets[ti].visible) ++t;
      size_t len = t - start;
      if (len == 0 || len < static_cast<size_t>(min_run)) continue;
      q = trial[start].obs[ob].targets[ti].size();
      sysid::Sequence seq;
      seq.u.resize(static_cast<Eigen::Index>(len), 2);
      seq.y.resize(static_cast<Eigen::Index>(len), q);
      for (size_t k = 0; k < len; ++k) {
        const StepRecord& s = trial[start + k];
        const world::Action& a = s.actions[ob];
        const auto row = static_cast<Eigen::Index>(k);
        seq.u(row, 0) = a.v;
        seq.u(row, 1) = a.phi;
        for (int j = 0; j < q; ++j) seq.y(row, j) = s.obs[ob].targets[ti].v[static_cast<size_t>(j)];
      }
      d.episodes.push_back(std::move(seq));
    }
  }
  for (int j = 0; j < q; ++j) d.output_names.push_back(fmt::format("y{}", j));
  return d;
}

}  // namespace cvarl::experiment
