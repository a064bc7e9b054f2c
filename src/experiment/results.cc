#include "cvarl/experiment/results.h"

#include <fmt/format.h>

namespace cvarl::experiment {

nlohmann::json to_json(const Evaluation& e) {
  nlohmann::json endings = nlohmann::json::object();
  for (int k = 0; k < kNumEndings; ++k) {
    endings[ending_name(static_cast<Ending>(k))] = e.endings[static_cast<size_t>(k)];
  }
  return {{"trials", e.trials},
          {"shoot_success", e.shoot_success},
          {"pass_success", e.pass_success},
          {"clean_pass", e.clean_pass},
          {"collisions", e.collisions},
          {"avg_steps", e.avg_steps},
          {"endings", std::move(endings)},
          {"shooter_still", e.shooter_still},
          {"shooter_wall_steps", e.shooter_wall_steps},
          {"collisions_after_pass", e.collisions_after_pass},
          {"ball_wall_steps", e.ball_wall_steps},
          {"ball_corner_steps", e.ball_corner_steps}};
}

nlohmann::json to_json(const Table1Row& r, bool with_candidates) {
  nlohmann::json j = {
      {"phase", r.phase}, {"observer", r.observer},   {"target", r.target}, {"l", r.l},
      {"n", r.n},         {"log_det_R", r.log_det_R}, {"aic", r.aic},
      {"lag_at_cap", r.lag_at_cap}, {"order_at_cap", r.order_at_cap}};
  if (with_candidates) {
    nlohmann::json c = nlohmann::json::array();
    for (const auto& k : r.candidates) {
      c.push_back({{"l", k.l}, {"n", k.n}, {"log_det_R", k.log_det_R}, {"aic", k.aic}});
    }
    j["candidates"] = std::move(c);
  }
  return j;
}

std::vector<Curve> curves_from_outcomes(const std::string& phase,
                                        const std::vector<TrialOutcome>& outcomes, int window) {
  Curve pass{phase, "pass_success", window, {}}, shoot{phase, "shoot_success", window, {}},
      coll{phase, "collision", window, {}}, steps{phase, "avg_steps", window, {}};
  for (size_t start = 0; start + static_cast<size_t>(window) <= outcomes.size();
       start += static_cast<size_t>(window)) {
    double p = 0, s = 0, c = 0, st = 0;
    for (size_t k = start; k < start + static_cast<size_t>(window); ++k) {
      p += outcomes[k].pass;
      s += outcomes[k].goal;
      c += outcomes[k].collision;
      st += outcomes[k].steps;
    }
    pass.values.push_back(p / window);
    shoot.values.push_back(s / window);
    coll.values.push_back(c / window);
    steps.values.push_back(st / window);
  }
  return {pass, shoot, coll, steps};
}

std::string curves_csv(const std::vector<Curve>& curves) {
  std::string out = "phase,metric,window_index,trial_end,value\n";
  for (const auto& c : curves) {
    for (size_t i = 0; i < c.values.size(); ++i) {
      out += fmt::format("{},{},{},{},{:.6f}\n", c.phase, c.metric, i, (i + 1) * c.window,
                         c.values[i]);
    }
  }
  return out;
}

}  // namespace cvarl::experiment
