// Identification on arrays: the Dataset of sysid/dataset.h built from
// per-episode matrices, identify(), the model file, evaluate(), the free run
// and the one-step predictor from their least-squares initial states, and the
// online estimator. cvarl/sysid.py gives them their Python interface.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "bindings.h"
#include "cvarl/core/error.h"
#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/dataset.h"
#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/initial_state.h"
#include "cvarl/sysid/model.h"

namespace py = pybind11;

namespace cvarl::python {
namespace {

using Matrices = std::vector<Eigen::MatrixXd>;

sysid::Dataset make_dataset(const Matrices& us, const Matrices& ys,
                            const std::vector<std::string>& input_names,
                            const std::vector<std::string>& output_names) {
  if (us.size() != ys.size()) {
    throw InputError("u has " + std::to_string(us.size()) + " episodes, y has " +
                     std::to_string(ys.size()));
  }
  sysid::Dataset d;
  d.input_names = input_names;
  d.output_names = output_names;
  for (std::size_t e = 0; e < us.size(); ++e) {
    if (us[e].rows() != ys[e].rows()) {
      throw InputError("episode " + std::to_string(e) + ": u has " + std::to_string(us[e].rows()) +
                       " rows, y has " + std::to_string(ys[e].rows()));
    }
    if (us[e].cols() != d.inputs() || ys[e].cols() != d.outputs()) {
      throw InputError("episode " + std::to_string(e) + ": " + std::to_string(us[e].cols()) +
                       " inputs and " + std::to_string(ys[e].cols()) + " outputs, expected " +
                       std::to_string(d.inputs()) + " and " + std::to_string(d.outputs()));
    }
    d.episodes.push_back({us[e], ys[e]});
  }
  return d;
}

double finite_or_nan(double x) { return std::isfinite(x) ? x : std::nan(""); }

py::dict result_dict(const sysid::IdentifyResult& r) {
  py::dict out;
  out["model"] = r.model;
  py::list lags;
  for (const auto& c : r.lags) {
    py::dict row;
    row["l"] = c.l;
    row["log_det_R"] = finite_or_nan(c.log_det_R);
    row["aic"] = finite_or_nan(c.aic);
    lags.append(row);
  }
  out["lags"] = lags;
  py::list rows;
  for (const auto& c : r.candidates) {
    py::dict row;
    row["l"] = c.l;
    row["n"] = c.n;
    row["log_det_R"] = finite_or_nan(c.log_det_R);
    row["aic"] = finite_or_nan(c.aic);
    row["spectral_radius"] = finite_or_nan(c.spectral_radius);
    row["predictor_radius"] = finite_or_nan(c.predictor_radius);
    row["stable"] = c.stable();
    rows.append(row);
  }
  out["candidates"] = rows;
  out["samples"] = r.samples;
  out["max_lag"] = r.max_lag;
  out["max_order"] = r.max_order;
  out["lag_at_cap"] = r.lag_at_cap;
  out["order_at_cap"] = r.order_at_cap;
  out["canonical_correlations"] = r.canonical_correlations;
  out["spectral_radius"] = r.spectral_radius;
  out["predictor_radius"] = r.predictor_radius;
  out["stable"] = r.stable();
  return out;
}

py::dict errors_dict(const sysid::PredictionErrors& e) {
  py::dict out;
  out["samples"] = e.samples;
  out["one_step_mse"] = e.one_step_mse;
  out["free_run_mse"] = e.free_run_mse;
  out["one_step_total"] = e.one_step_total;
  out["free_run_total"] = e.free_run_total;
  out["one_step_fit"] = e.one_step_fit;
  out["free_run_fit"] = e.free_run_fit;
  out["one_step_fit_mean"] = e.one_step_fit_mean;
  out["free_run_fit_mean"] = e.free_run_fit_mean;
  return out;
}

// The one-step predictor's inputs w = [u y] (T x (m + q)).
Eigen::MatrixXd joined(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
  Eigen::MatrixXd w(y.rows(), u.cols() + y.cols());
  w << u, y;
  return w;
}

// evaluate()'s weights of the initial state's least squares: the inverse of
// each output's standard deviation over y (0 for a constant output), so the
// start does not depend on the outputs' units.
Eigen::VectorXd output_weights(const Eigen::MatrixXd& y) {
  const Eigen::RowVectorXd mean = y.colwise().sum() / static_cast<double>(y.rows());
  const Eigen::VectorXd spread = (y.rowwise() - mean).colwise().squaredNorm().transpose();
  Eigen::VectorXd w(y.cols());
  for (Eigen::Index j = 0; j < y.cols(); ++j) {
    w(j) = spread(j) > 0 ? 1.0 / std::sqrt(spread(j) / static_cast<double>(y.rows())) : 0.0;
  }
  return w;
}

void check_rows(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
  if (u.rows() != y.rows()) {
    throw InputError("u has " + std::to_string(u.rows()) + " rows, y has " +
                     std::to_string(y.rows()));
  }
}

}  // namespace

void bind_sysid(py::module_& m) {
  py::class_<sysid::Model>(m, "Model", "A CVA model in innovation form (sysid/model.h).")
      .def_readonly("l", &sysid::Model::l)
      .def_readonly("n", &sysid::Model::n)
      .def_readonly("m", &sysid::Model::m)
      .def_readonly("q", &sysid::Model::q)
      .def_readonly("A", &sysid::Model::A)
      .def_readonly("B", &sysid::Model::B)
      .def_readonly("C", &sysid::Model::C)
      .def_readonly("D", &sysid::Model::D)
      .def_readonly("K", &sysid::Model::K)
      .def_readonly("R", &sysid::Model::R)
      .def_readonly("u_mean", &sysid::Model::u_mean)
      .def_readonly("y_mean", &sysid::Model::y_mean)
      .def_readonly("state_map", &sysid::Model::state_map)
      .def_readonly("input_names", &sysid::Model::input_names)
      .def_readonly("output_names", &sysid::Model::output_names)
      .def_readonly("log_det_R", &sysid::Model::log_det_R)
      .def_readonly("aic", &sysid::Model::aic)
      .def("to_json", [](const sysid::Model& model) { return model_to_json(model).dump(1) + "\n"; })
      .def("save", [](const sysid::Model& model, const std::string& path) {
        sysid::save_model(model, path);
      });
  m.def("load_model", [](const std::string& path) { return sysid::load_model(path); });
  m.def("parse_model", &sysid::parse_model, py::arg("text"), py::arg("source"));

  m.def(
      "identify",
      [](const Matrices& us, const Matrices& ys, const std::vector<std::string>& input_names,
         const std::vector<std::string>& output_names, int min_lag, int max_lag, int max_order,
         double ridge, bool closed_loop) {
        const sysid::Dataset d = make_dataset(us, ys, input_names, output_names);
        sysid::IdentifyOptions opt;
        opt.min_lag = min_lag;
        opt.max_lag = max_lag;
        opt.max_order = max_order;
        opt.ridge = ridge;
        opt.closed_loop = closed_loop;
        sysid::IdentifyResult r;
        {
          py::gil_scoped_release release;
          r = sysid::identify(d, opt);
        }
        return result_dict(r);
      },
      py::arg("us"), py::arg("ys"), py::arg("input_names"), py::arg("output_names"),
      py::arg("min_lag"), py::arg("max_lag"), py::arg("max_order"), py::arg("ridge"),
      py::arg("closed_loop"));

  m.def(
      "evaluate",
      [](const sysid::Model& model, const Matrices& us, const Matrices& ys) {
        const sysid::Dataset d = make_dataset(us, ys, model.input_names, model.output_names);
        return errors_dict(sysid::evaluate(model, d));
      },
      py::arg("model"), py::arg("us"), py::arg("ys"));
  m.def("initial_state",
        [](const sysid::Model& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
          check_rows(u, y);
          return sysid::initial_state(model, u, y, output_weights(y));
        });
  m.def("free_run", &sysid::free_run, py::arg("model"), py::arg("u"), py::arg("x0"));
  // One-step predictions y_hat(t) for t = 0 .. T-1 from the predictor's
  // least-squares x(0), and that x(0) (both as evaluate() scores them).
  m.def("one_step",
        [](const sysid::Model& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
          check_rows(u, y);
          const sysid::Model p = sysid::one_step_predictor(model);
          const Eigen::MatrixXd w = joined(u, y);
          const Eigen::VectorXd x0 = sysid::initial_state(p, w, y, output_weights(y));
          return py::make_tuple(sysid::free_run(p, w, x0), x0);
        });

  py::class_<sysid::OnlineEstimator>(m, "OnlineEstimator",
                                     "The steady-state Kalman predictor fed one step at a time.")
      .def(py::init<const sysid::Model&>())
      .def("reset", &sysid::OnlineEstimator::reset)
      .def(
          "observe",
          [](sysid::OnlineEstimator& e, const Eigen::VectorXd& y) -> Eigen::VectorXd {
            return e.observe(y);
          },
          py::arg("y"))
      .def(
          "commit", [](sysid::OnlineEstimator& e, const Eigen::VectorXd& u) { e.commit(u); },
          py::arg("u"))
      .def("ahead", &sysid::OnlineEstimator::ahead, py::arg("pending"))
      .def_property_readonly(
          "state", [](const sysid::OnlineEstimator& e) -> Eigen::VectorXd { return e.state(); })
      .def_property_readonly("steps", &sysid::OnlineEstimator::steps)
      .def_property_readonly("dim", &sysid::OnlineEstimator::dim);
}

}  // namespace cvarl::python
