#include "cvarl/sysid/initial_state.h"

#include <Eigen/QR>
#include <algorithm>
#include <string>

#include "cvarl/core/error.h"

namespace cvarl::sysid {

namespace {

// Time steps whose regression rows are stacked under the triangular factor
// before each QR reduction.
constexpr Eigen::Index kBlockSteps = 256;

// u must be T x m (T x 0 when m = 0) and y T x q.
void check_sizes(const Model& model, const Eigen::MatrixXd& u, Eigen::Index rows,
                 Eigen::Index outputs, const char* what) {
  if (u.cols() != model.m || outputs != model.q || u.rows() != rows) {
    throw InputError(std::string(what) + ": an episode of " + std::to_string(u.cols()) +
                     " inputs and " + std::to_string(outputs) + " outputs (" +
                     std::to_string(u.rows()) + " and " + std::to_string(rows) +
                     " rows) for a model of " + std::to_string(model.m) + " and " +
                     std::to_string(model.q));
  }
}

// u(t) - u_mean; empty when m = 0 (no row of an empty matrix is read).
Eigen::VectorXd centred_input(const Model& model, const Eigen::MatrixXd& u, Eigen::Index t) {
  if (model.m == 0) return Eigen::VectorXd();
  return u.row(t).transpose() - model.u_mean;
}

}  // namespace

Eigen::VectorXd initial_state(const Model& model, const Eigen::MatrixXd& u,
                              const Eigen::MatrixXd& y, const Eigen::VectorXd& output_weights) {
  check_sizes(model, u, y.rows(), y.cols(), "initial_state");
  const Eigen::Index n = model.n, q = model.q, T = y.rows();
  if (output_weights.size() != 0 && output_weights.size() != q) {
    throw InputError("initial_state: " + std::to_string(output_weights.size()) +
                     " output weights for " + std::to_string(q) + " outputs");
  }
  if (n == 0 || T == 0) return Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd w = output_weights.size() == q ? output_weights : Eigen::VectorXd::Ones(q);
  // Rows [C A^t | y(t) - y_mean - C x_u(t) - D du(t)] of the augmented
  // regression, under the (n+1)-column triangular factor of the rows before.
  Eigen::MatrixXd stack(n + 1 + kBlockSteps * q, n + 1);
  Eigen::Index factor_rows = 0, rows = 0;
  Eigen::MatrixXd observed = model.C;  // C A^t
  Eigen::VectorXd x_u = Eigen::VectorXd::Zero(n);
  for (Eigen::Index t = 0; t < T; ++t) {
    const Eigen::VectorXd du = centred_input(model, u, t);
    Eigen::VectorXd residual = y.row(t).transpose() - model.y_mean - model.C * x_u;
    if (model.m > 0) residual -= model.D * du;
    stack.block(rows, 0, q, n) = w.asDiagonal() * observed;
    stack.block(rows, n, q, 1) = w.cwiseProduct(residual);
    rows += q;
    observed = observed * model.A;
    x_u = model.A * x_u;
    if (model.m > 0) x_u += model.B * du;
    if (rows + q > stack.rows() || t + 1 == T) {
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(stack.topRows(rows));
      factor_rows = std::min(rows, n + 1);
      stack.topRows(factor_rows) =
          qr.matrixQR().topRows(factor_rows).triangularView<Eigen::Upper>();
      rows = factor_rows;
    }
  }
  // |[C A^t] x0 - r|^2 = |R11 x0 - r1|^2 + const: the same minimiser.
  const Eigen::MatrixXd r11 = stack.topLeftCorner(factor_rows, n);
  const Eigen::VectorXd r1 = stack.block(0, n, factor_rows, 1);
  return Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(r11).solve(r1);
}

Eigen::MatrixXd free_run(const Model& model, const Eigen::MatrixXd& u, const Eigen::VectorXd& x0) {
  check_sizes(model, u, u.rows(), model.q, "free_run");
  if (x0.size() != model.n) {
    throw InputError("free_run: an initial state of " + std::to_string(x0.size()) +
                     " entries for a model of order " + std::to_string(model.n));
  }
  const Eigen::Index T = u.rows();
  Eigen::MatrixXd y_hat(T, model.q);
  Eigen::VectorXd x = x0;
  for (Eigen::Index t = 0; t < T; ++t) {
    Eigen::VectorXd y = model.C * x + model.y_mean;
    Eigen::VectorXd next = model.A * x;
    if (model.m > 0) {
      const Eigen::VectorXd du = centred_input(model, u, t);
      y += model.D * du;
      next += model.B * du;
    }
    y_hat.row(t) = y.transpose();
    x.swap(next);
  }
  return y_hat;
}

Model one_step_predictor(const Model& model) {
  const Eigen::Index n = model.n, m = model.m, q = model.q;
  Model p = model;
  p.m = static_cast<int>(m + q);
  p.A = model.A - model.K * model.C;
  // (block assignments: with m = 0 the input blocks are empty)
  p.B.resize(n, m + q);
  p.B.leftCols(m) = model.B - model.K * model.D;
  p.B.rightCols(q) = model.K;
  p.D = Eigen::MatrixXd::Zero(q, m + q);
  p.D.leftCols(m) = model.D;
  p.u_mean.resize(m + q);
  p.u_mean.head(m) = model.u_mean;
  p.u_mean.tail(q) = model.y_mean;
  p.input_names.insert(p.input_names.end(), model.output_names.begin(), model.output_names.end());
  p.state_map.resize(0, 0);
  return p;
}

}  // namespace cvarl::sysid
