// The results of a run and their JSON form (docs/formats.md): `format`,
// `schema_version`, `seed`, `table1` rows
// (phase, observer, target, l, n, log_det_R, aic), `evaluation`, `table2`
// (before, after), `comparison` (baselines), `swap` (model swap check).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cvarl/experiment/rollout.h"
#include "cvarl/sysid/cva.h"

namespace cvarl::experiment {

// results.json's "schema_version": rises whenever its keys change; readers
// refuse every other (docs/formats.md, "Versions").
inline constexpr int kResultsSchemaVersion = 3;

struct Table1Row {
  std::string phase;  // "simulation" or "real"
  std::string observer, target;
  int l = 0, n = 0;
  double log_det_R = 0, aic = 0;
  // The chosen l or n lies on the search bound (max_lag, max_order).
  bool lag_at_cap = false, order_at_cap = false;
  std::vector<sysid::Candidate> candidates;  // every n tried at the chosen l
};

// A learning curve: success rate per window of trials.
struct Curve {
  std::string phase;   // "passer" or "shooter" (and "relearn_...")
  std::string metric;  // "pass_success", "shoot_success", "collision"
  int window = 0;
  std::vector<double> values;
};

nlohmann::json to_json(const Evaluation& e);
nlohmann::json to_json(const Table1Row& r, bool with_candidates);
std::vector<Curve> curves_from_outcomes(const std::string& phase,
                                        const std::vector<TrialOutcome>& outcomes, int window);
std::string curves_csv(const std::vector<Curve>& curves);

}  // namespace cvarl::experiment
