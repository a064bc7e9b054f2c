// `cvarl predict`: one-step and free-run (simulation) errors and fit % of a
// saved model on a CSV record with the model's column names.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "cvarl/core/csv.h"
#include "cvarl/core/error.h"
#include "cvarl/sysid/estimator.h"

namespace {

struct PredictArgs {
  std::string model, data, episode_column;
  bool json = false;
};

cvarl::app::Command kPredict(
    "predict", "One-step and free-run prediction errors and fit % of a model on a CSV record",
    [](CLI::App& sub) {
      auto a = std::make_shared<PredictArgs>();
      sub.add_option("--model", a->model, "model JSON written by cvarl identify --save")
          ->required();
      sub.add_option("--data", a->data, "CSV file with the model's input and output columns")
          ->required();
      sub.add_option("--episode-column", a->episode_column,
                     "column whose changes of value start a new episode");
      sub.add_flag("--json", a->json, "print the errors as JSON");
      sub.footer(
          "Example:\n  cvarl predict --model dryer.json --data ../shared/data/daisy/dryer.csv");
      return [a] {
        const cvarl::sysid::Model model = cvarl::sysid::load_model(a->model);
        const cvarl::sysid::Dataset data = [&] {
          const cvarl::CsvTable table = cvarl::read_csv(a->data);
          return cvarl::sysid::dataset_from_csv(table, model.input_names, model.output_names,
                                                a->episode_column);
        }();
        const cvarl::sysid::PredictionErrors e = [&] {
          try {
            return cvarl::sysid::evaluate(model, data);
          } catch (const cvarl::InputError& err) {
            throw cvarl::InputError(a->data + ": " + err.what());
          }
        }();
        // A finite model can still overflow (entries near 1e300, or a free
        // run of an unstable model over a long record): no inf or NaN is
        // printed as if it were a result.
        if (!std::isfinite(e.one_step_total) || !std::isfinite(e.free_run_total)) {
          throw cvarl::InputError(a->model + ": the predictions on " + a->data +
                                  " overflow (one-step MSE " + fmt::format("{}", e.one_step_total) +
                                  ", free-run MSE " + fmt::format("{}", e.free_run_total) +
                                  "): the model is unstable or its values are too large");
        }
        if (a->json) {
          nlohmann::json j;
          j["samples"] = e.samples;
          j["outputs"] = model.output_names;
          j["one_step_mse"] = e.one_step_mse;
          j["free_run_mse"] = e.free_run_mse;
          j["one_step_total"] = e.one_step_total;
          j["free_run_total"] = e.free_run_total;
          // NaN (an output constant over the scored samples) is written as null.
          j["one_step_fit"] = e.one_step_fit;
          j["free_run_fit"] = e.free_run_fit;
          j["one_step_fit_mean"] = e.one_step_fit_mean;
          j["free_run_fit_mean"] = e.free_run_fit_mean;
          std::fputs((j.dump(1) + "\n").c_str(), stdout);
          return 0;
        }
        std::string out = fmt::format(
            "# {} on {}: l = {}, n = {}, {} scored samples, each prediction from its "
            "least-squares initial state\n",
            a->model, a->data, model.l, model.n, e.samples);
        out += fmt::format("{:<24} {:>14} {:>14} {:>14} {:>14}\n", "output", "one-step MSE",
                           "free-run MSE", "one-step fit %", "free-run fit %");
        for (std::size_t i = 0; i < e.one_step_mse.size(); ++i) {
          out += fmt::format("{:<24} {:>14.6g} {:>14.6g} {:>14.2f} {:>14.2f}\n",
                             model.output_names[i], e.one_step_mse[i], e.free_run_mse[i],
                             e.one_step_fit[i], e.free_run_fit[i]);
        }
        out += fmt::format("{:<24} {:>14.6g} {:>14.6g} {:>14.2f} {:>14.2f}\n", "total (mean)",
                           e.one_step_total, e.free_run_total, e.one_step_fit_mean,
                           e.free_run_fit_mean);
        std::fputs(out.c_str(), stdout);
        return 0;
      };
    });

}  // namespace
