#include "cvarl/experiment/protocol.h"

#include <fmt/format.h>

#include <cstdio>

#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"
#include "cvarl/core/random.h"
#include "cvarl/env/keeper_policy.h"

namespace cvarl::experiment {

std::uint64_t trial_seed(std::uint64_t run_seed, int phase, int index) {
  return mix_seed(mix_seed(run_seed * 1315423911ULL + static_cast<std::uint64_t>(phase)) +
                  static_cast<std::uint64_t>(index));
}

bool is_scripted(const world::WorldSpec& spec, int robot) {
  return spec.robots[static_cast<size_t>(robot)].role == world::Role::Goalkeeper;
}

std::vector<Behaviour> scene_behaviour(const world::WorldSpec& spec, Behaviour others) {
  std::vector<Behaviour> b(spec.robots.size(), others);
  for (size_t r = 0; r < b.size(); ++r) {
    if (is_scripted(spec, static_cast<int>(r))) b[r] = Behaviour::Scripted;
  }
  return b;
}

Identification identify_all(const world::WorldSpec& spec, const std::vector<TrialRecord>& data,
                            const SysidConfig& cfg, const std::string& phase) {
  Identification id;
  int robots = static_cast<int>(spec.robots.size());
  id.models.resize(static_cast<size_t>(robots));
  sysid::IdentifyOptions opt;
  opt.max_lag = cfg.max_lag;
  opt.max_order = cfg.max_order;
  opt.method = sysid::IdentifyMethod::kScan;  // the experiment's (SysidConfig)
  // The robots that learn model what they see; scripted ones model nothing.
  int pairs = 0;
  for (int r = 0; r < robots; ++r) {
    if (!is_scripted(spec, r)) pairs += static_cast<int>(modelled_targets(spec, r).size());
  }
  Progress progress(phase + ": identify", pairs, "models");
  int done = 0;
  for (int r = 0; r < robots; ++r) {
    if (is_scripted(spec, r)) continue;
    for (int t : modelled_targets(spec, r)) {
      // The history length is searched up to max_lag, or up to the longest
      // one the pair's in-view data supports when that is shorter (a short
      // real-world run, a target rarely seen); none at all is an error.
      int lag = cfg.max_lag;
      sysid::Dataset d = pair_dataset(data, r, t, 2 * lag + 2);
      while (lag > 1 && !sysid::enough_data_for_lag(d, lag)) {
        --lag;
        d = pair_dataset(data, r, t, 2 * lag + 2);
      }
      const std::string pair =
          spec.robots[static_cast<size_t>(r)].name + "-" + target_name(spec, r, t);
      if (!sysid::enough_data_for_lag(d, lag)) {
        throw InputError(fmt::format(
            "{}: identify {}: too few in-view samples ({} rows) for even a history length of 1; "
            "run more trials",
            phase, pair, d.rows()));
      }
      if (lag < cfg.max_lag) {
        std::fprintf(stderr,
                     "%s: identify %s: %ld in-view rows, history length searched up to %d "
                     "(max_lag %d)\n",
                     phase.c_str(), pair.c_str(), static_cast<long>(d.rows()), lag, cfg.max_lag);
      }
      opt.max_lag = lag;
      sysid::IdentifyResult res = sysid::identify(d, opt);
      Table1Row row;
      row.phase = phase;
      row.observer = spec.robots[static_cast<size_t>(r)].name;
      row.target = target_name(spec, r, t);
      row.l = res.model.l;
      row.n = res.model.n;
      row.log_det_R = res.model.log_det_R;
      row.aic = res.model.aic;
      row.lag_at_cap = res.lag_at_cap;
      row.order_at_cap = res.order_at_cap;
      row.candidates = res.candidates;
      id.rows.push_back(row);
      id.models[static_cast<size_t>(r)].push_back(std::move(res.model));
      progress.update(++done);
    }
  }
  progress.finish();
  return id;
}

Eigen::MatrixXd replay_states(StateSource& source, int robot,
                              const std::vector<TrialRecord>& data) {
  size_t rows = 0;
  for (const auto& t : data) rows += t.size();
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows), source.state().size());
  Eigen::Index k = 0;
  for (const auto& trial : data) {
    source.reset();
    for (const auto& step : trial) {
      source.observe(step.obs[static_cast<size_t>(robot)], step.state);
      out.row(k++) = source.state().transpose();
      source.commit(step.actions[static_cast<size_t>(robot)]);
    }
  }
  return out;
}

TrialOptions base_trial_options(const ExperimentConfig& cfg, std::uint64_t seed, bool real) {
  TrialOptions o;
  o.run_seed = seed;
  o.max_hold = cfg.learn.max_hold;
  o.gamma = cfg.learn.gamma;
  if (real && cfg.schedule.real_passer_after_pass == "back") {
    o.passer_stops_after_pass = true;
    o.passer_back_steps = cfg.schedule.passer_back_steps;
  }
  return o;
}

std::vector<TrialOutcome> run_trials(env::Env& env, Team& team,
                                     const std::vector<Behaviour>& behaviour,
                                     const TrialOptions& opt, std::vector<TrialRecord>* record) {
  const int robots = env.num_robots();
  const size_t nr = static_cast<size_t>(robots);
  // A robot's current decision: the action it holds since `state`.
  struct Held {
    bool active = false;
    int action = 0;
    std::uint64_t key = 0;
    int steps = 0;
    Eigen::VectorXd state;
    StepReward reward;  // discounted sum since the decision
    double discount = 1;
  };
  std::vector<TrialOutcome> outcomes;
  outcomes.reserve(static_cast<size_t>(opt.trials));
  int first = 0;
  if (opt.resume != nullptr) {
    if (static_cast<int>(opt.resume->size()) > opt.trials) {
      throw InputError(fmt::format("{}: resuming after {} trials of {}", opt.label,
                                   opt.resume->size(), opt.trials));
    }
    outcomes = *opt.resume;
    first = static_cast<int>(outcomes.size());
  }
  std::vector<world::Action> random_actions(nr), actions(nr);
  std::vector<Held> held(nr);
  RandomHoldPolicy random(robots, opt.hold_min, opt.hold_max);
  Progress progress(opt.label, opt.trials);
  auto learns = [&](size_t i) { return behaviour[i] == Behaviour::Learn && team.agents[i]; };
  auto decides = [&](size_t i) {
    return behaviour[i] == Behaviour::Learn || behaviour[i] == Behaviour::Explore ||
           behaviour[i] == Behaviour::Greedy;
  };
  // Robots standing still neither look nor estimate: nobody reads their
  // observations or states (their action is kActions[0], stop). Scripted
  // robots read the true state instead of a camera.
  const env::KeeperPolicy keeper(env.spec());
  std::vector<char> still(nr, 0), blind(nr, 0);
  for (size_t i = 0; i < nr; ++i) {
    still[i] = behaviour[i] == Behaviour::Still ? 1 : 0;
    blind[i] = still[i] || behaviour[i] == Behaviour::Scripted ? 1 : 0;
  }
  struct Guard {
    env::Env& env;
    ~Guard() { env.set_blind({}); }
  } guard{env};
  env.set_blind(blind);
  if (first > 0) progress.update(first);
  for (int k = first; k < opt.trials; ++k) {
    std::uint64_t s = trial_seed(opt.run_seed, opt.phase, k);
    std::mt19937_64 rng(s);
    double frac = opt.trials > 1 ? static_cast<double>(k) / (opt.trials - 1) : 1.0;
    double eps = opt.eps_start + (opt.eps_end - opt.eps_start) * frac;
    const env::StepResult* r = &env.reset(s);
    random.reset();
    for (auto& src : team.sources) src->reset();
    for (auto& h : held) h.active = false;
    TrialOutcome outcome;
    TrialRecord rec;
    bool passed = false;
    int steps_after_pass = 0;  // steps run since the step with the pass
    while (true) {
      random.act(rng, random_actions);
      for (size_t i = 0; i < nr; ++i) {
        if (still[i]) {
          actions[i] = world::kActions[0];
          continue;
        }
        if (behaviour[i] == Behaviour::Scripted) {
          actions[i] = keeper.act(env.state(), static_cast<int>(i));
          continue;
        }
        StateSource& src = *team.sources[i];
        src.observe(r->obs[i], env.state());
        int chosen = 0;
        const bool done_passing = passed && opt.passer_stops_after_pass &&
                                  behaviour[i] != Behaviour::Learn &&
                                  env.spec().robots[i].role == world::Role::Passer;
        if (done_passing) {
          // The passer's task ended with its pass: it stops, after backing
          // out of the shooter's way with passer_back_steps.
          chosen = steps_after_pass < opt.passer_back_steps ? 4 : 0;
        } else if (behaviour[i] == Behaviour::Random) {
          chosen = action_index(random_actions[i]);
        } else if (decides(i)) {
          Held& h = held[i];
          Agent& agent = *team.agents[i];
          std::uint64_t key = agent.key(src.state());
          if (!h.active || key != h.key || h.steps >= opt.max_hold) {
            if (h.active && learns(i))
              agent.learn(h.state, h.action, h.reward, src.state(), false, h.steps);
            const double e = behaviour[i] == Behaviour::Learn     ? eps
                             : behaviour[i] == Behaviour::Explore ? opt.explore_rate
                                                                  : 0.0;
            h.action = agent.act(src.state(), rng, e);
            h.key = key;
            h.steps = 0;
            h.state = src.state();
            h.reward = {};
            h.discount = 1;
            h.active = true;
          }
          chosen = h.action;
        }
        actions[i] = world::kActions[static_cast<size_t>(chosen)];
        src.commit(actions[i]);
      }
      if (record != nullptr) {
        StepRecord& sr = rec.emplace_back();
        sr.obs = r->obs;
        sr.state = env.state();
        sr.actions = actions;
      }
      r = &env.step(actions);
      accumulate(outcome, *r, env.spec(), env.state());
      if (passed) ++steps_after_pass;
      passed = passed || r->events.pass;
      for (size_t i = 0; i < nr; ++i) {
        Held& h = held[i];
        if (decides(i)) h.steps += 1;
        if (!learns(i)) continue;
        const env::RobotReward& step = r->rewards[i];
        h.reward.task += h.discount * step.task;
        h.reward.collision += h.discount * step.collision;
        h.discount *= opt.gamma;
      }
      bool terminal = r->terminated || (opt.pass_ends_trial && r->events.pass);
      if (record != nullptr) record_outcome(rec.back(), *r);
      if (terminal || r->truncated) {
        for (size_t i = 0; i < nr; ++i) {
          if (!learns(i)) continue;
          StateSource& src = *team.sources[i];
          src.observe(r->obs[i], env.state());  // s' to bootstrap a truncated trial
          Held& h = held[i];
          team.agents[i]->learn(h.state, h.action, h.reward, src.state(), terminal, h.steps);
          team.agents[i]->end_trial();
        }
        break;
      }
    }
    outcomes.push_back(outcome);
    if (record != nullptr) record->push_back(std::move(rec));
    progress.update(k + 1);
    if (opt.after_trial) opt.after_trial(k + 1, outcomes);
  }
  progress.finish();
  return outcomes;
}

double learner_score(world::Role role, const Evaluation& v, double collision_weight) {
  const int task = role == world::Role::Shooter ? v.shoot_success : v.pass_success;
  return task - collision_weight * v.collisions;
}

}  // namespace cvarl::experiment
