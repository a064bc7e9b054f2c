// Internal: the pieces both identification methods share (the window
// layout, one lag's canonical variates and regression covariances, the
// innovation-form model at an order, the map back to data units, AIC), in
// scaled units unless said (docs/sysid.md, "The algorithm").
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <initializer_list>
#include <vector>

#include "cvarl/sysid/cva.h"
#include "window_covariance.h"

namespace cvarl::sysid::internal {

using Indices = std::vector<Eigen::Index>;

// Orders tried when max_order is -1: at most this many (and at most l q).
constexpr int kDefaultOrderCap = 30;

inline Eigen::MatrixXd sub(const Eigen::MatrixXd& S, const Indices& rows, const Indices& cols) {
  return S(rows, cols);
}

// Positions of the variables of lag l inside the window vector of max lag L:
// the sample at time t + s, channel c, sits at (s + L) d + c.
struct WindowLayout {
  Eigen::Index L, d, m, q;
  Eigen::Index at(Eigen::Index s, Eigen::Index c) const { return (s + L) * d + c; }
  // [u(t+s0-1) .. u(t+s0-l), y(t+s0-1) .. y(t+s0-l)]: the past at t + s0.
  Indices past(Eigen::Index l, Eigen::Index s0) const {
    Indices idx;
    for (Eigen::Index i = 1; i <= l; ++i)
      for (Eigen::Index c = 0; c < m; ++c) idx.push_back(at(s0 - i, c));
    for (Eigen::Index i = 1; i <= l; ++i)
      for (Eigen::Index c = 0; c < q; ++c) idx.push_back(at(s0 - i, m + c));
    return idx;
  }
  // [v(t) .. v(t+l-1)] of the inputs (first = 0) or outputs (first = m).
  Indices future(Eigen::Index l, Eigen::Index first, Eigen::Index count) const {
    Indices idx;
    for (Eigen::Index i = 0; i < l; ++i)
      for (Eigen::Index c = 0; c < count; ++c) idx.push_back(at(i, first + c));
    return idx;
  }
  Indices now(Eigen::Index first, Eigen::Index count) const { return future(1, first, count); }
};

// The index lists one after the other.
Indices concat(std::initializer_list<Indices> parts);

// The Cholesky factor of `a`; an InputError naming `what` if it fails.
Eigen::LLT<Eigen::MatrixXd> cholesky(const Eigen::MatrixXd& a, const char* what);

// log det of a symmetric positive definite matrix (-inf if it is not).
double log_det_spd(const Eigen::MatrixXd& a);

// Everything computed at one history length l, in scaled units.
struct LagFit {
  int l = 0;
  int max_n = 0;
  Eigen::VectorXd correlations;  // canonical correlations, largest first
  Eigen::MatrixXd J;             // max_n x l(m+q): canonical variates of the past
  // Covariance of [u(t); x(t); x(t+1); y(t)] with x the max_n variates.
  Eigen::MatrixXd big;
};

LagFit fit_lag(const WindowCovariance& wc, int m, int q, int l, int max_order, bool closed_loop);

// The innovation-form model of order n at one lag, in scaled units.
Model build_model(const LagFit& fit, int m, int q, int n);

// Back to data units: u = u_mean + su * u~, y = y_mean + sy * y~.
void unscale(Model* model, const Scaling& s);

// Every matrix and the chosen log|R| and AIC are finite.
bool finite(const Model& m);

// AIC = N log|R| + 2 f M with Larimore's small-sample factor
// f = N / (N - (M/q + (q+1)/2)); +inf when the denominator is <= 0.
double corrected_aic(double log_det_R, double params, int q, long samples);

// Names, the finiteness check and both spectral radii of the chosen model.
void finish(IdentifyResult* result, const Dataset& data, const Scaling& scaling);

// The scan method: every (l, n) for l = min_lag .. L on the windows of lag
// L, log|R_n| of the state regression, and the lag-price rule; the chosen
// model in data units (names and radii are set by finish()).
IdentifyResult identify_scan(const Dataset& data, const IdentifyOptions& options,
                             const Scaling& scaling, int L, double log_scale);

}  // namespace cvarl::sysid::internal
