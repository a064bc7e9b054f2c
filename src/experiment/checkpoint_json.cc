// The JSON codecs of a checkpoint's payloads (docs/formats.md): trial
// outcomes as named objects, and an identification's Table 1 rows (with
// their candidates) and models. Doubles round-trip bit-exactly; a NaN or
// infinity is a string.
#include "cvarl/experiment/checkpoint_json.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cvarl/core/json_reader.h"
#include "cvarl/core/printable.h"
#include "cvarl/sysid/model.h"
#include "experiment/checkpoint_errors.h"

namespace cvarl::experiment {

using internal::damaged;
using internal::int_from;
using nlohmann::json;

namespace {

// ---- JSON numbers that may not be finite -------------------------------

json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

bool bool_from(const json& j, const std::string& where, const std::string& key) {
  if (!j.is_boolean()) damaged(where, "key '" + key + "': expected true or false");
  return j.get<bool>();
}

double number_from(const json& j, const std::string& where, const std::string& key) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  damaged(where, "key '" + key + "': expected a number");
}

// The members of TrialOutcome a checkpoint holds (all but accumulate's
// bookkeeping `still`), by name.
constexpr std::array<const char*, 8> kOutcomeFlags = {
    "goal",     "pass",         "clean_pass",         "collision",
    "ball_out", "ball_escaped", "touched_after_pass", "shooter_still"};
constexpr std::array<const char*, 4> kOutcomeCounts = {"steps", "shooter_wall_steps",
                                                       "ball_wall_steps", "ball_corner_steps"};
constexpr const char* kCollisionAfterPass = "collision_after_pass";

json outcome_to_json(const TrialOutcome& o) {
  return {{"goal", o.goal},
          {"pass", o.pass},
          {"clean_pass", o.clean_pass},
          {"collision", o.collision},
          {"steps", o.steps},
          {"ball_out", o.ball_out},
          {"ball_escaped", o.ball_escaped},
          {"touched_after_pass", o.touched_after_pass},
          {"shooter_still", o.shooter_still},
          {"shooter_wall_steps", o.shooter_wall_steps},
          {kCollisionAfterPass, o.collision_after_pass},
          {"ball_wall_steps", o.ball_wall_steps},
          {"ball_corner_steps", o.ball_corner_steps}};
}

TrialOutcome outcome_from_json(const json& j, const std::string& where, const std::string& key) {
  if (!j.is_object()) damaged(where, "key '" + key + "': expected an object");
  const std::string at = where + ": " + key;
  auto flag = [&](const char* name) {
    return bool_from(cvarl::member(j, at, name), where, key + "." + name);
  };
  auto count = [&](const char* name) {
    return static_cast<int>(cvarl::integer_in(cvarl::member(j, at, name), at, name, 0,
                                              std::numeric_limits<int>::max()));
  };
  for (const auto& [name, value] : j.items()) {
    const bool known =
        name == kCollisionAfterPass ||
        std::find(kOutcomeFlags.begin(), kOutcomeFlags.end(), name) != kOutcomeFlags.end() ||
        std::find(kOutcomeCounts.begin(), kOutcomeCounts.end(), name) != kOutcomeCounts.end();
    if (!known) damaged(where, fmt::format("key '{}.{}': unknown", key, printable(name)));
  }
  TrialOutcome o;
  o.goal = flag("goal");
  o.pass = flag("pass");
  o.clean_pass = flag("clean_pass");
  o.collision = flag("collision");
  o.steps = count("steps");
  o.ball_out = flag("ball_out");
  o.ball_escaped = flag("ball_escaped");
  o.touched_after_pass = flag("touched_after_pass");
  o.shooter_still = flag("shooter_still");
  o.shooter_wall_steps = count("shooter_wall_steps");
  o.collision_after_pass = flag(kCollisionAfterPass);
  o.ball_wall_steps = count("ball_wall_steps");
  o.ball_corner_steps = count("ball_corner_steps");
  // What one trial can hold: a clean pass is a pass, a collision after the
  // pass one of its collisions, and the step counts within its steps.
  auto require = [&](bool ok, const char* what) {
    if (!ok) damaged(where, fmt::format("key '{}': {}", key, what));
  };
  require(!o.clean_pass || o.pass, "clean_pass without a pass");
  require(!o.collision_after_pass || o.collision, "collision_after_pass without a collision");
  require(o.shooter_wall_steps <= o.steps, "shooter_wall_steps more than its steps");
  require(o.ball_wall_steps <= o.steps, "ball_wall_steps more than its steps");
  require(o.ball_corner_steps <= o.ball_wall_steps, "ball_corner_steps more than ball_wall_steps");
  return o;
}

}  // namespace

json outcomes_to_json(const std::vector<TrialOutcome>& outcomes) {
  json out = json::array();
  for (const auto& o : outcomes) out.push_back(outcome_to_json(o));
  return out;
}

std::vector<TrialOutcome> outcomes_from_json(const json& j, const std::string& where) {
  if (!j.is_array()) damaged(where, "key 'outcomes': expected an array");
  std::vector<TrialOutcome> out;
  out.reserve(j.size());
  for (size_t k = 0; k < j.size(); ++k) {
    out.push_back(outcome_from_json(j[k], where, fmt::format("outcomes[{}]", k)));
  }
  return out;
}

json identification_to_json(const Identification& id) {
  json rows = json::array();
  for (const Table1Row& r : id.rows) {
    json cands = json::array();
    for (const sysid::Candidate& c : r.candidates) {
      cands.push_back({{"l", c.l},
                       {"n", c.n},
                       {"log_det_R", number(c.log_det_R)},
                       {"aic", number(c.aic)},
                       {"spectral_radius", number(c.spectral_radius)},
                       {"predictor_radius", number(c.predictor_radius)}});
    }
    rows.push_back({{"phase", r.phase},
                    {"observer", r.observer},
                    {"target", r.target},
                    {"l", r.l},
                    {"n", r.n},
                    {"log_det_R", number(r.log_det_R)},
                    {"aic", number(r.aic)},
                    {"lag_at_cap", r.lag_at_cap},
                    {"order_at_cap", r.order_at_cap},
                    {"candidates", std::move(cands)}});
  }
  json models = json::array();
  for (const auto& per_robot : id.models) {
    json m = json::array();
    for (const sysid::Model& model : per_robot) m.push_back(sysid::model_to_json(model));
    models.push_back(std::move(m));
  }
  return {{"rows", std::move(rows)}, {"models", std::move(models)}};
}

Identification identification_from_json(const json& j, const std::string& where) {
  Identification id;
  const json& rows = cvarl::member(j, where, "rows");
  if (!rows.is_array()) damaged(where, "key 'rows': expected an array");
  for (size_t k = 0; k < rows.size(); ++k) {
    const std::string w = fmt::format("{}: rows[{}]", where, k);
    const json& r = rows[k];
    Table1Row row;
    row.phase = cvarl::string_in(cvarl::member(r, w, "phase"), w, "phase");
    row.observer = cvarl::string_in(cvarl::member(r, w, "observer"), w, "observer");
    row.target = cvarl::string_in(cvarl::member(r, w, "target"), w, "target");
    row.l = int_from(cvarl::member(r, w, "l"), w, "l");
    row.n = int_from(cvarl::member(r, w, "n"), w, "n");
    row.log_det_R = number_from(cvarl::member(r, w, "log_det_R"), w, "log_det_R");
    row.aic = number_from(cvarl::member(r, w, "aic"), w, "aic");
    row.lag_at_cap = bool_from(cvarl::member(r, w, "lag_at_cap"), w, "lag_at_cap");
    row.order_at_cap = bool_from(cvarl::member(r, w, "order_at_cap"), w, "order_at_cap");
    const json& cands = cvarl::member(r, w, "candidates");
    if (!cands.is_array()) damaged(w, "key 'candidates': expected an array");
    for (size_t c = 0; c < cands.size(); ++c) {
      const std::string wc = fmt::format("{}: candidates[{}]", w, c);
      const json& v = cands[c];
      auto value = [&](const char* name) {
        return number_from(cvarl::member(v, wc, name), wc, name);
      };
      sysid::Candidate cand{int_from(cvarl::member(v, wc, "l"), wc, "l"),
                            int_from(cvarl::member(v, wc, "n"), wc, "n"), value("log_det_R"),
                            value("aic")};
      cand.spectral_radius = value("spectral_radius");
      cand.predictor_radius = value("predictor_radius");
      row.candidates.push_back(cand);
    }
    id.rows.push_back(std::move(row));
  }
  const json& models = cvarl::member(j, where, "models");
  if (!models.is_array()) damaged(where, "key 'models': expected an array");
  for (size_t r = 0; r < models.size(); ++r) {
    if (!models[r].is_array())
      damaged(where, fmt::format("key 'models[{}]': expected an array", r));
    std::vector<sysid::Model> per_robot;
    for (size_t k = 0; k < models[r].size(); ++k) {
      per_robot.push_back(
          sysid::model_from_json(models[r][k], fmt::format("{}: models[{}][{}]", where, r, k)));
    }
    id.models.push_back(std::move(per_robot));
  }
  return id;
}

}  // namespace cvarl::experiment
