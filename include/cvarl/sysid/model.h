// The identified model: a linear state-space model in innovation form, in the
// data's own units (docs/sysid.md, "The model file"):
//
//   x(t+1) = A x(t) + B (u(t) - u_mean) + K e(t)
//   y(t)   = C x(t) + D (u(t) - u_mean) + y_mean + e(t),   cov e = R
//
// together with the CVA state map that estimates x(t) from the last l inputs
// and outputs.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cvarl::sysid {

struct Model {
  int l = 0;                         // history length (lag) of the state map
  int n = 0;                         // state order
  int m = 0;                         // inputs
  int q = 0;                         // outputs
  Eigen::MatrixXd A, B, C, D, K, R;  // n x n, n x m, q x n, q x m, n x q, q x q
  Eigen::VectorXd u_mean, y_mean;    // m, q
  // n x l(m+q): x(t) = state_map * (p(t) - centring), with the past
  // p(t) = [u(t-1)..u(t-l), y(t-1)..y(t-l)] and centring the means repeated
  // in the same layout; this is [I_n 0] U of the paper applied to p(t).
  Eigen::MatrixXd state_map;
  std::vector<std::string> input_names, output_names;
  double log_det_R = 0.0;  // log |R| in data units
  double aic = 0.0;        // AIC of the chosen candidate (docs/sysid.md)
};

// The past vector p(t) - centring of `model` from the rows t-1 .. t-l of u and
// y (t >= l), in the layout of state_map's columns.
Eigen::VectorXd centred_past(const Model& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                             long t);

// x(t) = state_map * (p(t) - centring), the CVA window estimate of the state.
Eigen::VectorXd window_state(const Model& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                             long t);

// Largest eigenvalue modulus of A (0 for n = 0); the model is stable when < 1.
double spectral_radius(const Eigen::MatrixXd& A);

// JSON with the keys l, n, A, B, C, D, K, u_mean, y_mean (DESIGN's contract)
// plus m, q, R, state_map, input_names, output_names, log_det_R, aic.
// Matrices are lists of rows. Doubles are written with round-trip precision.
nlohmann::json model_to_json(const Model& model);

// The inverse of model_to_json. `source` names the file in messages. Checks
// every key's presence, type, shape and finiteness and throws InputError
// naming the key. m and q come from u_mean and y_mean; R, state_map, names,
// log_det_R and aic are optional (defaults: R empty, state_map zero, names
// u1.., y1.., 0).
Model model_from_json(const nlohmann::json& j, const std::string& source);

// Writes the model file atomically / reads and validates it. Every problem
// with the file (not JSON, a number beyond a double, a bad key, l > 1000,
// n > 10000, a state map over 5e7 coefficients) is an InputError naming it.
void save_model(const Model& model, const std::filesystem::path& path);
Model load_model(const std::filesystem::path& path);
// load_model on text already read; `source` names it in messages.
Model parse_model(const std::string& text, const std::string& source);

}  // namespace cvarl::sysid
