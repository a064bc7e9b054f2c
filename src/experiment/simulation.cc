// The simulation protocol: estimate, identify, learn in turn, evaluate; the
// baselines on the same harness and budget.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "cvarl/core/error.h"
#include "cvarl/experiment/agent_payload.h"
#include "cvarl/experiment/checkpoint_json.h"
#include "cvarl/experiment/checkpointed_trials.h"
#include "cvarl/experiment/step_store.h"
#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/sim_env.h"

namespace cvarl::experiment {

namespace {

std::vector<TrialRecord> estimate(env::Env& env, const ExperimentConfig& cfg, std::uint64_t seed,
                                  StepStore& store) {
  Team team;
  for (int r = 0; r < env.num_robots(); ++r) {
    team.sources.push_back(make_raw_source(env.spec(), r));
    team.agents.push_back(nullptr);
  }
  TrialOptions opt;
  opt.trials = cfg.sysid.estimate_trials;
  opt.run_seed = seed;
  opt.phase = kPhaseEstimate;
  opt.hold_min = cfg.sysid.hold_min;
  opt.hold_max = cfg.sysid.hold_max;
  opt.label = "estimating phase";
  std::vector<TrialRecord> data;
  const std::vector<Behaviour> random = scene_behaviour(env.spec(), Behaviour::Random);
  checkpointed_trials(
      store, "sim.estimate", [&]() -> env::Env& { return env; }, env.spec(), team, random, opt,
      store.every_sim(), &data);
  return data;
}

// Learning in turn and the evaluation, for one way of making states.
MethodResult learn_and_evaluate(env::Env& env, Team& team, const ExperimentConfig& cfg,
                                std::uint64_t seed, const std::string& method, StepStore& store) {
  const world::WorldSpec& spec = env.spec();
  // A scene without a passer (a shooter against a keeper) has no passer turns.
  const int passer_index = spec.robot_index(world::Role::Passer);
  const bool has_passer = passer_index >= 0;
  const size_t passer = static_cast<size_t>(std::max(passer_index, 0));
  const size_t shooter = static_cast<size_t>(spec.robot_index(world::Role::Shooter));
  MethodResult out;
  out.method = method;
  auto phase_label = [&](const char* what) { return fmt::format("{}: {}", method, what); };
  auto get_env = [&]() -> env::Env& { return env; };
  // Checkpointed steps are named "<method>.<robot>.<stage>" and "<method>.evaluation".
  auto trials = [&](const std::string& step, const std::vector<Behaviour>& b,
                    const TrialOptions& opt, std::vector<TrialRecord>* record, int keep) {
    return checkpointed_trials(store, method + "." + step, get_env, spec, team, b, opt,
                               store.every_sim(), record, keep);
  };

  // What every trial of this method shares: the run's seed and the action
  // hold of the semi-Markov decisions.
  TrialOptions base = base_trial_options(cfg, seed);
  // The evaluation's trials (`label` must outlive them).
  auto evaluation_options = [&](const std::string& label) {
    TrialOptions o = base;
    o.trials = cfg.evaluation.sim_trials;
    o.phase = kPhaseEvaluate;
    o.label = label.c_str();
    return o;
  };

  bool learning = team.agents[shooter] != nullptr;
  if (learning) {
    // A turn's learners and their curves, kept for a later choice.
    struct Learners {
      std::vector<std::unique_ptr<Agent>> agents;
      std::vector<std::vector<Curve>> curves;
      std::vector<double> scores;  // their validation scores
    };
    // The choice among learners: the first with the highest score, starting
    // from `first` (which a tie keeps).
    auto best_of = [](const std::vector<double>& score, size_t first) {
      size_t best = first;
      for (size_t k = 0; k < score.size(); ++k) {
        if (score[k] > score[best]) best = k;
      }
      return best;
    };
    auto validate = [&](size_t robot, const std::vector<Behaviour>& b, int phase,
                        bool pass_ends_trial, const std::string& tag, const std::string& who) {
      std::vector<Behaviour> bv = b;
      bv[robot] = Behaviour::Greedy;
      TrialOptions vopt = base;
      vopt.pass_ends_trial = pass_ends_trial;
      vopt.trials = cfg.schedule.restart_trials;
      vopt.phase = phase + 500;  // the same validation trials for every learner
      std::string l3 = phase_label(fmt::format("{} validation", who).c_str());
      vopt.label = l3.c_str();
      return summarise(trials(fmt::format("{}.validation", tag), bv, vopt, nullptr, 0));
    };
    auto score_of = [&](world::Role role, const Evaluation& v) {
      return learner_score(role, v, cfg.schedule.restart_collision_weight);
    };
    // One robot's turn: its modules learn for two thirds of its trials, then
    // it coordinates them and re-learns for the rest; the others behave as
    // `b`. With [schedule] restarts K > 1 the turn is run K times from the
    // same untrained agent on independent trial seeds, each learner plays
    // restart_trials greedy validation trials, and the one with the highest
    // validation score (its task successes - restart_collision_weight per
    // trial with a collision) goes on; candidate 0 is the K = 1 run
    // (docs/learning.md, "Learners chosen among restarts"). With `keep`, every learner (as it was
    // after its validation) and its curves are kept there too.
    auto turn = [&](size_t robot, std::vector<Behaviour> b, int n, int phase, bool pass_ends_trial,
                    const char* name, int restarts, Learners* keep = nullptr) {
      const std::unique_ptr<Agent> untrained = restarts > 1 ? team.agents[robot]->clone() : nullptr;
      const world::Role role = spec.robots[robot].role;
      std::unique_ptr<Agent> best;
      std::vector<Curve> best_curves;
      double best_score = 0;
      for (int k = 0; k < restarts; ++k) {
        if (k > 0) team.agents[robot] = untrained->clone();
        const std::string tag = k == 0 ? name : fmt::format("{}.restart{}", name, k);
        const int ph = phase + 1000 * k;
        std::vector<Behaviour> bl = b;
        bl[robot] = Behaviour::Learn;
        TrialOptions opt = base;
        opt.pass_ends_trial = pass_ends_trial;
        opt.eps_start = cfg.learn.epsilon_start;
        opt.eps_end = cfg.learn.epsilon_end;
        opt.gamma = cfg.learn.gamma;
        const int modules = n * 2 / 3;
        const std::string who = restarts > 1
                                    ? fmt::format("{} (learner {}/{})", name, k + 1, restarts)
                                    : std::string(name);
        std::string l1 = phase_label(fmt::format("{} modules", who).c_str());
        std::string l2 = phase_label(fmt::format("{} coordination", who).c_str());
        opt.trials = modules;
        opt.phase = ph;
        opt.label = l1.c_str();
        auto o = trials(fmt::format("{}.modules", tag), bl, opt, nullptr, 0);
        team.agents[robot]->coordinate();
        opt.trials = n - modules;
        opt.phase = ph + 10;
        opt.label = l2.c_str();
        auto o2 = trials(fmt::format("{}.coordination", tag), bl, opt, nullptr, 0);
        o.insert(o.end(), o2.begin(), o2.end());
        auto c = curves_from_outcomes(name, o, cfg.schedule.curve_window);
        if (restarts <= 1) {
          out.curves.insert(out.curves.end(), c.begin(), c.end());
          return;
        }
        const Evaluation v = validate(robot, b, phase, pass_ends_trial, tag, who);
        const double score = score_of(role, v);
        out.restarts.push_back({name, k, v, score});
        if (keep != nullptr) {
          keep->agents.push_back(team.agents[robot]->clone());
          keep->curves.push_back(c);
          keep->scores.push_back(score);
        }
        if (k == 0 || score > best_score) {
          best_score = score;
          best = std::move(team.agents[robot]);
          best_curves = std::move(c);
        }
      }
      team.agents[robot] = std::move(best);
      out.curves.insert(out.curves.end(), best_curves.begin(), best_curves.end());
    };
    // The passer learns with the shooter standing still; then the passer is
    // frozen and the shooter learns. Scripted robots play throughout.
    if (has_passer) {
      turn(passer, scene_behaviour(spec, Behaviour::Still), cfg.schedule.passer_trials,
           kPhasePasser, true, "passer", cfg.schedule.restarts);
    }
    // With a second turn for the passer, the shooter's learners are
    // validated again with the passer as it is after it (the partner of the
    // evaluation), and the best by the sum of both validation scores goes
    // on; a tie keeps the turn's own choice.
    const bool passer_again = has_passer && cfg.schedule.passer_again_trials > 0;
    const bool final_choice = cfg.schedule.restarts > 1 && passer_again;
    Learners shooters;
    const size_t shooter_curves = out.curves.size();
    turn(shooter, scene_behaviour(spec, Behaviour::Greedy), cfg.schedule.shooter_trials,
         kPhaseShooter, false, "shooter", cfg.schedule.restarts,
         final_choice ? &shooters : nullptr);
    // [schedule] passer_again_trials: the passer's second turn, the shooter
    // playing, trials running on after a pass; the modules learn too.
    if (passer_again) {
      team.agents[passer]->keep_modules_learning();
      turn(passer, scene_behaviour(spec, Behaviour::Greedy), cfg.schedule.passer_again_trials,
           kPhasePasserAgain, false, "passer_again", cfg.schedule.restarts);
    }
    if (final_choice) {
      const std::vector<Behaviour> b = scene_behaviour(spec, Behaviour::Greedy);
      const size_t first = out.restarts.size();
      for (size_t k = 0; k < shooters.agents.size(); ++k) {
        team.agents[shooter] = shooters.agents[k]->clone();
        const std::string tag =
            k == 0 ? std::string("shooter_final") : fmt::format("shooter_final.restart{}", k);
        const std::string who =
            fmt::format("shooter, final choice (learner {}/{})", k + 1, shooters.agents.size());
        const Evaluation v = validate(shooter, b, kPhaseShooterFinal, false, tag, who);
        out.restarts.push_back(
            {"shooter_final", static_cast<int>(k), v, score_of(world::Role::Shooter, v)});
      }
      std::vector<double> score(shooters.agents.size());
      for (size_t k = 0; k < score.size(); ++k) {
        score[k] = out.restarts[first + k].score + shooters.scores[k];
      }
      const size_t chosen = best_of(shooters.scores, 0);  // the turn's own choice
      const size_t best = best_of(score, chosen);
      team.agents[shooter] = std::move(shooters.agents[best]);
      // The shooter's learning curves are the chosen learner's.
      auto it = out.curves.begin() + static_cast<std::ptrdiff_t>(shooter_curves);
      const auto& chosen_curves = shooters.curves[chosen];
      out.curves.erase(it, it + static_cast<std::ptrdiff_t>(chosen_curves.size()));
      out.curves.insert(out.curves.begin() + static_cast<std::ptrdiff_t>(shooter_curves),
                        shooters.curves[best].begin(), shooters.curves[best].end());
    }
  }

  const std::vector<Behaviour> eval =
      scene_behaviour(spec, learning ? Behaviour::Greedy : Behaviour::Random);
  std::string l = phase_label("evaluation");
  const TrialOptions opt = evaluation_options(l);
  std::vector<TrialRecord> recorded;
  out.evaluation = summarise(trials("evaluation", eval, opt, &recorded, 2));
  for (size_t k = 0; k < recorded.size() && k < 2; ++k)
    out.samples.push_back(std::move(recorded[k]));
  for (size_t r = 0; r < team.agents.size(); ++r) {
    const auto& a = team.agents[r];
    out.agents.push_back(a ? a->to_json() : nlohmann::json());
    out.agent_notes.push_back(a                                     ? a->describe()
                              : is_scripted(spec, static_cast<int>(r)) ? "scripted"
                                                                     : "random");
  }
  return out;
}

Team make_team(const std::string& method, const world::WorldSpec& spec, const ModelSet* models,
               const std::vector<TrialRecord>& data, const ExperimentConfig& cfg) {
  Team team;
  for (int r = 0; r < static_cast<int>(spec.robots.size()); ++r) {
    if (is_scripted(spec, r)) {
      // Scripted robots read the true state; their source is never observed.
      team.sources.push_back(make_raw_source(spec, r));
      team.agents.push_back(nullptr);
      continue;
    }
    std::unique_ptr<StateSource> src;
    if (method == "cva") {
      src = make_cva_source(spec, r, (*models)[static_cast<size_t>(r)], cfg.learn.axes_per_target);
    } else if (method == "raw" || method == "random") {
      src = make_raw_source(spec, r);
    } else if (method == "window") {
      src = make_window_source(spec, r, cfg.baselines.window);
    } else if (method == "true_state") {
      src = make_true_source(spec, r);
    } else {
      throw InputError("unknown method " + method);
    }
    std::unique_ptr<Agent> agent;
    if (method != "random") {
      Eigen::MatrixXd samples = replay_states(*src, r, data);
      agent = make_modular_agent(src->segments(), spec.robots[static_cast<size_t>(r)].role, samples,
                                 cfg.learn);
    }
    team.sources.push_back(std::move(src));
    team.agents.push_back(std::move(agent));
  }
  return team;
}

}  // namespace

SimulationResult run_simulation(const ExperimentConfig& cfg, std::uint64_t seed, StepStore& store,
                                int threads) {
  const world::WorldSpec& spec = cfg.world;
  auto env = make_sim_env(spec);
  SimulationResult res;
  res.estimate_data = estimate(*env, cfg, seed, store);
  const std::string id_step = "sim.identify";
  if (store.finished(id_step)) {
    res.identification = identification_from_json(store.load(id_step), store.source_of(id_step));
  } else {
    res.identification = identify_all(spec, res.estimate_data, cfg.sysid, "simulation");
    if (store.keeps()) store.finish(id_step, identification_to_json(res.identification));
  }
  // The CVA robots and every baseline learn and are evaluated independently:
  // each method's trials are seeded by trial_seed() alone and reset its
  // environment, so each method may run on its own thread and environment
  // with the same results in any schedule (docs/protocol.md, "Determinism and threads").
  std::vector<std::string> methods = {"cva"};
  methods.insert(methods.end(), cfg.baselines.methods.begin(), cfg.baselines.methods.end());
  std::vector<Team> teams(methods.size());
  std::vector<MethodResult> results(methods.size());
  auto run_method = [&](size_t k, env::Env& e) {
    teams[k] = make_team(methods[k], spec, k == 0 ? &res.identification.models : nullptr,
                         res.estimate_data, cfg);
    results[k] = learn_and_evaluate(e, teams[k], cfg, seed, methods[k], store);
  };
  const size_t lanes = std::min(methods.size(), static_cast<size_t>(std::max(1, threads)));
  if (lanes <= 1) {
    for (size_t k = 0; k < methods.size(); ++k) run_method(k, *env);
  } else {
    // Lanes take the methods in order; an error stops new methods from
    // starting and the first method's error (in method order) is rethrown.
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    std::vector<std::exception_ptr> errors(methods.size());
    auto lane = [&] {
      auto lane_env = make_sim_env(spec);
      for (size_t k = next++; k < methods.size() && !failed; k = next++) {
        try {
          run_method(k, *lane_env);
        } catch (...) {
          errors[k] = std::current_exception();
          failed = true;
        }
      }
    };
    std::vector<std::thread> pool;
    for (size_t i = 1; i < lanes; ++i) pool.emplace_back(lane);
    lane();
    for (auto& t : pool) t.join();
    for (const auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  }
  res.team = std::move(teams[0]);
  res.cva = std::move(results[0]);
  for (size_t k = 1; k < methods.size(); ++k) res.comparison.push_back(std::move(results[k]));
  return res;
}

}  // namespace cvarl::experiment
