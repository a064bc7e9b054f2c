#include "cvarl/experiment/transfer.h"

#include <fmt/format.h>

#include "cvarl/core/error.h"
#include "cvarl/experiment/agent_payload.h"
#include "cvarl/experiment/checkpoint_json.h"
#include "cvarl/experiment/checkpointed_trials.h"
#include "cvarl/experiment/step_store.h"
#include "cvarl/experiment/delayed_action_source.h"
#include "cvarl/experiment/sim_env.h"
#include "cvarl/sysid/error_ratio.h"
#include "cvarl/vision/pinhole_camera.h"
#include "cvarl/vision/rendered_camera.h"
#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/mujoco_physics.h"
#include "cvarl/world/real_spec.h"

namespace cvarl::experiment {

namespace {

// Index of `target` among the modelled targets of `robot`, or -1.
int model_slot(const world::WorldSpec& spec, int robot, int target_index) {
  auto t = modelled_targets(spec, robot);
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] == target_index) return static_cast<int>(k);
  }
  return -1;
}

// The paper's swap check: each robot's own real data predicted by its own
// model and by the other robot's model of the corresponding target (the
// ball, and the other robot).
nlohmann::json swap_check(const world::WorldSpec& spec, const Identification& id,
                          const std::vector<TrialRecord>& data) {
  nlohmann::json out = nlohmann::json::object();
  int passer = spec.robot_index(world::Role::Passer);
  int shooter = spec.robot_index(world::Role::Shooter);
  if (passer < 0 || shooter < 0) return out;
  constexpr int kBall = 0, kOther = 2;
  for (int target : {kBall, kOther}) {
    for (auto [user, owner] : {std::pair{shooter, passer}, std::pair{passer, shooter}}) {
      int own_slot = model_slot(spec, user, target);
      int other_slot = model_slot(spec, owner, target);
      if (own_slot < 0 || other_slot < 0) continue;
      sysid::Dataset d = pair_dataset(data, user, target);
      const sysid::Model& own = id.models[static_cast<size_t>(user)][static_cast<size_t>(own_slot)];
      const sysid::Model& other =
          id.models[static_cast<size_t>(owner)][static_cast<size_t>(other_slot)];
      const sysid::PredictionErrors pe_own = sysid::evaluate(own, d);
      const sysid::PredictionErrors pe_swap = sysid::evaluate(other, d);
      const sysid::ErrorRatios ratios = sysid::error_ratios(pe_own, pe_swap);
      double e_own = pe_own.one_step_total;
      double e_swap = pe_swap.one_step_total;
      const std::string& user_name = spec.robots[static_cast<size_t>(user)].name;
      const std::string& owner_name = spec.robots[static_cast<size_t>(owner)].name;
      std::string key = fmt::format("{}_with_{}_{}_model", user_name, owner_name,
                                    target == kBall ? "ball" : "other_robot");
      out[key] = {{"user", spec.robots[static_cast<size_t>(user)].name},
                  {"model_of", spec.robots[static_cast<size_t>(owner)].name},
                  {"target", target == kBall ? "ball" : "other robot"},
                  {"own_one_step_mse", e_own},
                  {"swapped_one_step_mse", e_swap},
                  {"ratio", e_own > 0 ? e_swap / e_own : 0.0},
                  {"normalised_ratio", ratios.normalised_ratio},
                  {"max_output_ratio", ratios.max_ratio},
                  {"free_run_ratio", ratios.free_run_ratio}};
    }
  }
  return out;
}

}  // namespace

std::unique_ptr<StateSource> real_world_source(const ExperimentConfig& cfg,
                                               std::unique_ptr<StateSource> sim) {
  if (!cfg.learn.real_lookahead) return sim;
  return with_action_delay(std::move(sim), cfg.real.latency_steps, /*look_ahead=*/true);
}

std::unique_ptr<world::Physics> make_real_physics(const ExperimentConfig& cfg) {
  // [real] physics / camera = "kinematic" / "analytic" put the
  // simulation's part back, to measure what each part of the gap costs.
  if (cfg.real.physics_kind == "kinematic") {
    // The simulation's physics with the real ball: its [real] deceleration,
    // kick and bounce where they are set.
    world::WorldSpec w = cfg.world;
    w.ball = cfg.real.ball(cfg.world.ball);
    return std::make_unique<world::KinematicPhysics>(w);
  }
  return std::make_unique<world::MujocoPhysics>(cfg.world, cfg.real);
}

std::unique_ptr<env::Env> make_real_env(const ExperimentConfig& cfg, std::uint64_t seed) {
  std::unique_ptr<world::Physics> physics = make_real_physics(cfg);
  std::unique_ptr<vision::Camera> camera;
  if (cfg.real.camera_kind == "analytic") {
    camera = make_experiment_camera(cfg.world, seed);
  } else {
    camera = std::make_unique<vision::RenderedCamera>(cfg.world, cfg.real, seed);
  }
  return std::make_unique<env::Env>(cfg.world, std::move(physics), std::move(camera));
}

RealResult run_real(const ExperimentConfig& cfg, std::uint64_t seed, SimulationResult& sim,
                    StepStore& store) {
  const world::WorldSpec& spec = cfg.world;
  const size_t nr = spec.robots.size();
  const int passer_index = spec.robot_index(world::Role::Passer);
  const size_t shooter = static_cast<size_t>(spec.robot_index(world::Role::Shooter));
  // The MuJoCo world and its GL context start only when a trial runs (a
  // resumed run whose real trials are all done never needs them).
  std::unique_ptr<env::Env> env;
  auto get_env = [&]() -> env::Env& {
    if (!env) env = make_real_env(cfg, seed);
    return *env;
  };
  const int every = store.every_real();
  RealResult res;

  // [learn] real_lookahead: from here on the estimators are fed the
  // commands as the real robots act on them ("keep" clones these sources),
  // and each robot decides on the state its models predict for the period
  // in which its command will act.
  for (auto& src : sim.team.sources) src = real_world_source(cfg, std::move(src));
  // The simulation's robots as they are, exploring 20 % of the time.
  TrialOptions opt = base_trial_options(cfg, seed, /*real=*/true);
  opt.explore_rate = cfg.learn.explore_real;
  opt.trials = cfg.evaluation.real_before_trials;
  opt.phase = kPhaseRealBefore;
  opt.label = "real: before learning";
  std::vector<TrialRecord> data;
  const bool need_data = !store.finished("real.transfer");
  res.before = summarise(checkpointed_trials(store, "real.before", get_env, spec, sim.team,
                                             scene_behaviour(spec, Behaviour::Explore), opt,
                                             every, &data, need_data ? -1 : 0));

  // Re-identify every model on the real data, and the swap check.
  if (store.finished("real.identify")) {
    nlohmann::json p = store.load("real.identify");
    const std::string where = store.source_of("real.identify");
    res.identification = identification_from_json(p, where);
    if (!p.contains("swap")) throw InputError(where + ": key 'swap': missing");
    res.swap = p["swap"];
  } else {
    res.identification = identify_all(spec, data, cfg.sysid, "real");
    res.swap = swap_check(spec, res.identification, data);
    if (store.keeps()) {
      nlohmann::json p = identification_to_json(res.identification);
      p["swap"] = res.swap;
      store.finish("real.identify", p);
    }
  }

  // New state layout; action values carried over through paired samples.
  // [learn] transfer = "keep": the simulation's models keep making the state
  // and its agents re-learn as they are (the new models serve Table 1 and
  // the swap check).
  const bool keep = cfg.learn.transfer == "keep";
  Team team;
  for (size_t r = 0; r < nr; ++r) {
    if (keep || is_scripted(spec, static_cast<int>(r))) {
      team.sources.push_back(sim.team.sources[r]->clone());
      continue;
    }
    team.sources.push_back(make_cva_source(spec, static_cast<int>(r), res.identification.models[r],
                                           cfg.learn.axes_per_target));
  }
  if (!need_data) {
    team.agents.resize(nr);
    const std::string where = store.source_of("real.transfer");
    const nlohmann::json p = store.load("real.transfer");
    if (!p.is_object() || !p.contains("agents")) {
      throw InputError(where + ": key 'agents': missing");
    }
    restore_agents(p["agents"], spec, team, where);
    if (p.contains("check")) res.transfer_check = p["check"];
    for (size_t r = 0; r < nr; ++r) {
      if (!team.agents[r] && !is_scripted(spec, static_cast<int>(r)))
        throw InputError(fmt::format("{}: key 'agents': no agent of robot {}", where, r));
    }
  } else {
    for (size_t r = 0; r < nr; ++r) {
      if (is_scripted(spec, static_cast<int>(r))) {
        team.agents.push_back(nullptr);
        continue;
      }
      auto old_src = sim.team.sources[r]->clone();
      Eigen::MatrixXd old_states = replay_states(*old_src, static_cast<int>(r), data);
      Eigen::MatrixXd new_states = replay_states(*team.sources[r], static_cast<int>(r), data);
      if (keep) {
        team.agents.push_back(load_agent(sim.team.agents[r]->to_json(), spec.robots[r].role));
      } else {
        team.agents.push_back(sim.team.agents[r]->transfer(team.sources[r]->segments(), old_states,
                                                           new_states, cfg.learn));
      }
      std::mt19937_64 rng_old(1), rng_new(1);  // unused by greedy choices
      long same = 0;
      for (Eigen::Index t = 0; t < old_states.rows(); ++t) {
        const Eigen::VectorXd so = old_states.row(t).transpose();
        const Eigen::VectorXd sn = new_states.row(t).transpose();
        same += sim.team.agents[r]->act(so, rng_old, 0.0) == team.agents[r]->act(sn, rng_new, 0.0);
      }
      res.transfer_check[spec.robots[r].name] = {
          {"samples", old_states.rows()},
          {"greedy_agreement", old_states.rows() > 0 ? static_cast<double>(same) /
                                                           static_cast<double>(old_states.rows())
                                                     : 0.0}};
    }
    if (store.keeps()) {
      std::vector<size_t> all(nr);
      for (size_t r = 0; r < nr; ++r) all[r] = r;
      store.finish("real.transfer",
                 {{"agents", agents_to_json(team, all)}, {"check", res.transfer_check}});
    }
  }
  data.clear();
  data.shrink_to_fit();

  // Re-learning in turn, as in the simulation, with semi-uniform exploration.
  opt.eps_start = cfg.learn.explore_real;
  opt.eps_end = cfg.learn.explore_real;
  opt.trials = cfg.schedule.relearn_trials;
  std::vector<Behaviour> b;
  if (passer_index >= 0) {
    b = scene_behaviour(spec, Behaviour::Greedy);
    b[static_cast<size_t>(passer_index)] = Behaviour::Learn;
    opt.phase = kPhaseRealPasser;
    opt.pass_ends_trial = true;
    opt.label = "real: passer re-learns";
    auto o = checkpointed_trials(store, "real.relearn_passer", get_env, spec, team, b, opt, every);
    auto c =
        curves_from_outcomes("real:relearn_passer", o, std::max(1, cfg.schedule.curve_window / 5));
    res.curves.insert(res.curves.end(), c.begin(), c.end());
  }
  b = scene_behaviour(spec, Behaviour::Greedy);
  b[shooter] = Behaviour::Learn;
  opt.phase = kPhaseRealShooter;
  opt.pass_ends_trial = false;
  opt.label = "real: shooter re-learns";
  auto o = checkpointed_trials(store, "real.relearn_shooter", get_env, spec, team, b, opt, every);
  auto c = curves_from_outcomes("real:relearn_shooter", o, std::max(1, cfg.schedule.curve_window / 5));
  res.curves.insert(res.curves.end(), c.begin(), c.end());

  // After learning: greedy trials.
  opt.trials = cfg.evaluation.real_after_trials;
  opt.phase = kPhaseRealAfter;
  opt.label = "real: after learning";
  std::vector<TrialRecord> after;
  res.after = summarise(checkpointed_trials(store, "real.after", get_env, spec, team,
                                            scene_behaviour(spec, Behaviour::Greedy), opt,
                                            every, &after, 2));
  for (size_t k = 0; k < after.size() && k < 2; ++k) res.samples.push_back(std::move(after[k]));
  for (const auto& a : team.agents) res.agents.push_back(a ? a->to_json() : nlohmann::json());
  return res;
}

}  // namespace cvarl::experiment
