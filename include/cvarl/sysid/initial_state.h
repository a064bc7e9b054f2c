// The free run (simulation) of a model over one episode, the initial state
// that fits it best, and the one-step predictor as a free run.
//
// Driven by the inputs alone, the model's output is linear in the initial
// state x0:
//
//   y_hat(t) = C A^t x0 + C x_u(t) + D (u(t) - u_mean) + y_mean,
//   x_u(0) = 0,  x_u(t+1) = A x_u(t) + B (u(t) - u_mean),
//
// so the x0 that minimises sum_t |y(t) - y_hat(t)|^2 over the episode is a
// linear least-squares solution (what MATLAB's compare and findstates and
// SLICOT's IB01CD compute for the simulation error).
#pragma once

#include <Eigen/Core>

#include "cvarl/sysid/model.h"

namespace cvarl::sysid {

// The least-squares initial state of the free run over rows 0 .. T-1 of u
// (T x m; T x 0 when m = 0, as in a Dataset) and y (T x q), minimising
// sum_t sum_j w_j^2 (y_j(t) - y_hat_j(t))^2 with `output_weights` w (q
// entries; empty: all 1). evaluate() weighs each output by the inverse of
// its spread, so that x0 does not depend on the outputs' units. The rows C A^t of the regression
// are formed by the recursion C A^(t+1) = (C A^t) A, never by powers, and reduced to an (n+1)-row
// triangular factor in blocks of time steps with Eigen's Householder QR, so memory stays O(n^2 + q
// n) however long the episode; the last step is a complete orthogonal decomposition, which gives
// the minimum-norm solution when some direction of the state is not seen in the outputs over the
// episode. An unstable A whose powers overflow gives a non-finite x0 (the caller's check on its
// errors reports it). Throws InputError if the sizes differ from the model's.
Eigen::VectorXd initial_state(const Model& model, const Eigen::MatrixXd& u,
                              const Eigen::MatrixXd& y,
                              const Eigen::VectorXd& output_weights = Eigen::VectorXd());

// y_hat(t) for t = 0 .. T-1 (T x q) of the free run from x0:
// x(t+1) = A x(t) + B (u(t) - u_mean), y_hat(t) = C x(t) + D (u(t) - u_mean)
// + y_mean. Throws InputError if the sizes differ from the model's.
Eigen::MatrixXd free_run(const Model& model, const Eigen::MatrixXd& u, const Eigen::VectorXd& x0);

// The model's steady-state Kalman predictor as a model driven by the inputs
// and the outputs, w = [u; y]:
//   x(t+1) = (A - K C) x(t) + (B - K D)(u(t) - u_mean) + K (y(t) - y_mean),
//   y_hat(t) = C x(t) + D (u(t) - u_mean) + y_mean,
// i.e. A - K C, [B - K D, K], C, [D, 0] with u_mean [u_mean; y_mean]. Its
// free run on [u y] is the one-step prediction, linear in x(0) in the same
// way, so initial_state() gives its least-squares start too.
Model one_step_predictor(const Model& model);

}  // namespace cvarl::sysid
