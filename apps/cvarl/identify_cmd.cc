// `cvarl identify`: CVA identification of a CSV record with AIC order
// selection; prints the candidate table in the layout of the paper's Table 1
// (docs/sysid.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "cvarl/core/csv.h"
#include "cvarl/core/error.h"
#include "cvarl/sysid/cva.h"

namespace {

// --ridge: CLI::Range lets NaN through (every comparison with it is false).
const CLI::Validator kFiniteNonNegative(
    [](std::string& text) -> std::string {
      double v = 0;
      if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v < 0) {
        return "must be a finite number >= 0, got " + text;
      }
      return "";
    },
    "FINITE>=0");

struct IdentifyArgs {
  std::string data, episode_column, save;
  std::vector<std::string> inputs, outputs;
  int max_lag = -1, min_lag = 1, max_order = -1;
  double ridge = 1e-8;
  bool json = false;
  bool closed_loop = false;
};

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

// "  (at the cap)" when the criterion's minimum lies on the search bound.
std::string cap_note(bool at_cap) { return at_cap ? "  (at the cap: a larger bound may choose more)" : ""; }

void print_table(const IdentifyArgs& a, const cvarl::sysid::IdentifyResult& r) {
  const auto& model = r.model;
  std::string out = fmt::format("# {}: {} inputs, {} outputs, N = {} samples\n", a.data, model.m,
                                model.q, r.samples);
  if (a.closed_loop) {
    out +=
        "# closed loop: future outputs corrected by the ARX predictor (no conditioning on future "
        "inputs)\n";
  }
  out += fmt::format("# history length: ARX model of the past, l = {} .. {}\n", r.lags.front().l,
                     r.max_lag);
  out += fmt::format("{:>4} {:>12} {:>14}\n", "l", "log|R|", "AIC");
  for (const auto& c : r.lags) {
    out += fmt::format("{:>4} {:>12.4f} {:>14.2f}{}\n", c.l, c.log_det_R, c.aic,
                       c.l == model.l ? "  <- chosen" + cap_note(r.lag_at_cap) : "");
  }
  out += fmt::format("# order at l = {}: n = 1 .. {}\n", model.l, r.max_order);
  out += fmt::format("{:>4} {:>4} {:>12} {:>14}\n", "l", "n", "log|R|", "AIC");
  for (const auto& c : r.candidates) {
    const bool chosen = c.l == model.l && c.n == model.n;
    std::string note = chosen ? "<- chosen" + cap_note(r.order_at_cap) : (c.stable() ? "" : "unstable");
    out += fmt::format("{:>4} {:>4} {:>12.4f} {:>14.2f}", c.l, c.n, c.log_det_R, c.aic);
    out += note.empty() ? "\n" : "  " + note + "\n";
  }
  out += fmt::format(
      "chosen: l = {}{}, n = {}{}, log|R| = {:.4f}, AIC = {:.2f}; spectral radius of A {:.4f}, "
      "of A-KC {:.4f}{}\n",
      model.l, r.lag_at_cap ? " (cap)" : "", model.n, r.order_at_cap ? " (cap)" : "",
      model.log_det_R, model.aic, r.spectral_radius, r.predictor_radius,
      r.stable() ? "" : " (UNSTABLE: no stable candidate)");
  std::fputs(out.c_str(), stdout);
}

void print_json(const cvarl::sysid::IdentifyResult& r, bool closed_loop) {
  nlohmann::json j;
  j["samples"] = r.samples;
  j["closed_loop"] = closed_loop;
  j["chosen"] = {
      {"l", r.model.l}, {"n", r.model.n}, {"log_det_R", r.model.log_det_R}, {"aic", r.model.aic}};
  j["spectral_radius"] = r.spectral_radius;
  j["predictor_radius"] = r.predictor_radius;
  j["stable"] = r.stable();
  j["canonical_correlations"] = r.canonical_correlations;
  j["max_lag"] = r.max_lag;
  j["max_order"] = r.max_order;
  j["lag_at_cap"] = r.lag_at_cap;
  j["order_at_cap"] = r.order_at_cap;
  nlohmann::json lags = nlohmann::json::array();
  for (const auto& c : r.lags) {
    lags.push_back(
        {{"l", c.l}, {"log_det_R", number_or_null(c.log_det_R)}, {"aic", number_or_null(c.aic)}});
  }
  j["lags"] = std::move(lags);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& c : r.candidates) {
    rows.push_back({{"l", c.l},
                    {"n", c.n},
                    {"log_det_R", number_or_null(c.log_det_R)},
                    {"aic", number_or_null(c.aic)},
                    {"spectral_radius", number_or_null(c.spectral_radius)},
                    {"predictor_radius", number_or_null(c.predictor_radius)},
                    {"stable", c.stable()}});
  }
  j["candidates"] = std::move(rows);
  j["model"] = cvarl::sysid::model_to_json(r.model);
  std::fputs((j.dump(1) + "\n").c_str(), stdout);
}

cvarl::app::Command kIdentify(
    "identify", "Identify a CVA state-space model from a CSV record (l and n by AIC)",
    [](CLI::App& sub) {
      auto a = std::make_shared<IdentifyArgs>();
      sub.add_option("--data", a->data, "CSV file with a header row")->required();
      sub.add_option("--inputs", a->inputs, "input columns, comma separated")->delimiter(',');
      sub.add_option("--outputs", a->outputs, "output columns, comma separated")
          ->delimiter(',')
          ->required();
      sub.add_option("--episode-column", a->episode_column,
                     "column whose changes of value start a new episode (no window straddles two)");
      sub.add_option("--max-lag", a->max_lag, "largest history length l tried (default: the largest the data support, at most 40)")
          ->check(CLI::Range(1, 200));
      sub.add_option("--min-lag", a->min_lag, "smallest history length l tried (default 1)")
          ->check(CLI::Range(1, 200));
      sub.add_option("--max-order", a->max_order, "largest order n tried at the chosen l (default min(l q, 30))")
          ->check(CLI::Range(1, 10000));
      sub.add_option("--ridge", a->ridge,
                     "covariance regularisation, relative to unit variance (default 1e-8)")
          ->check(kFiniteNonNegative);
      sub.add_option("--save", a->save, "write the chosen model as JSON (docs/sysid.md)");
      sub.add_flag(
          "--closed-loop", a->closed_loop,
          "data recorded under output feedback: correct the future outputs by a high-order "
          "ARX predictor instead of conditioning on the future inputs (docs/sysid.md)");
      sub.add_flag("--json", a->json, "print the result as JSON instead of the table");
      sub.footer(
          "Example:\n  cvarl identify --data ../shared/data/daisy/dryer.csv --inputs u_voltage "
          "--outputs y_air_temp --save dryer.json");
      return [a] {
        if (a->max_lag > 0 && a->min_lag > a->max_lag) {
          throw cvarl::InputError("--min-lag: " + std::to_string(a->min_lag) +
                                  " is above --max-lag " + std::to_string(a->max_lag));
        }
        cvarl::sysid::Dataset data = [&] {
          const cvarl::CsvTable table = cvarl::read_csv(a->data);
          return cvarl::sysid::dataset_from_csv(table, a->inputs, a->outputs, a->episode_column);
        }();
        cvarl::sysid::IdentifyOptions opt;
        opt.min_lag = a->min_lag;
        opt.max_lag = a->max_lag;
        opt.max_order = a->max_order;
        opt.ridge = a->ridge;
        opt.closed_loop = a->closed_loop;
        // The flags are checked above, so what identify() refuses is the
        // data: name the file.
        const cvarl::sysid::IdentifyResult r = [&] {
          try {
            return cvarl::sysid::identify(data, opt);
          } catch (const cvarl::InputError& e) {
            throw cvarl::InputError(a->data + ": " + e.what());
          }
        }();
        if (!a->save.empty()) cvarl::sysid::save_model(r.model, a->save);
        if (a->json) {
          print_json(r, a->closed_loop);
        } else {
          print_table(*a, r);
        }
        return 0;
      };
    });

}  // namespace
