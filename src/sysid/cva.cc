// CVA identification, the default method: the history length by the AIC of
// an ARX model of the past, the canonical variates at that lag, and the
// order by the AIC of each candidate's own one-step predictor; the scan
// method is in cva_scan.cc, the shared pieces in cva_parts.cc. Formulas and
// the reasons for each step are in docs/sysid.md.
#include "cvarl/sysid/cva.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cva_parts.h"
#include "cvarl/core/error.h"
#include "cvarl/sysid/estimator.h"
#include "window_covariance.h"

namespace cvarl::sysid {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::build_model;
using internal::cholesky;
using internal::corrected_aic;
using internal::finish;
using internal::finite;
using internal::fit_lag;
using internal::Indices;
using internal::LagFit;
using internal::log_det_spd;
using internal::sub;
using internal::unscale;
using internal::WindowLayout;
// Largest history length an automatic max lag reaches.
constexpr int kAutomaticLagCap = 40;

// AIC of the ARX models y(t) = D0 u(t) + sum_{i=1..p} G_i w(t-i) + e(t) for
// p = min_lag .. L on the common windows: one Cholesky of the covariance of
// [u(t); w(t-1); ..; w(t-L)] gives every p (leading blocks).
std::vector<LagCandidate> arx_lags(const internal::WindowCovariance& wc, int m, int q, int min_lag,
                                   double log_scale) {
  const WindowLayout w{wc.lag, wc.dim, m, q};
  const Index d = wc.dim, L = wc.lag;
  Indices Z = w.now(0, m);
  for (Index i = 1; i <= L; ++i)
    for (Index c = 0; c < d; ++c) Z.push_back(w.at(-i, c));
  const Indices Yt = w.now(m, q);
  const auto Lz = cholesky(sub(wc.S, Z, Z), "the past covariance");
  const MatrixXd G = Lz.matrixL().solve(sub(wc.S, Z, Yt));
  const MatrixXd Syy = sub(wc.S, Yt, Yt);
  std::vector<LagCandidate> out;
  for (Index p = min_lag; p <= L; ++p) {
    const auto Gp = G.topRows(m + p * d);
    const double ld = log_det_spd(Syy - Gp.transpose() * Gp) + log_scale;
    const double params = static_cast<double>(q) * (m + p * d) + q * (q + 1) / 2.0;
    out.push_back({static_cast<int>(p), ld, corrected_aic(ld, params, q, wc.windows)});
  }
  return out;
}

// The one-step innovations of a candidate's own predictor over the data
// (data units): x(l) by the window formula, then
// e = y - y_mean - C x - D du, x <- A x + B du + K e, scored for t >= l.
struct OwnInnovations {
  MatrixXd covariance;
  long samples = 0;
};

OwnInnovations own_innovations(const Model& model, const Dataset& data) {
  // In predictor form x(t+1) = (A - K C) x + (B - K D) du + K dy, so each
  // block of rows costs one matrix product for the driving terms, one n x n
  // product per step and one product for the innovations.
  constexpr Index kBlock = 4096;
  const Index n = model.n, q = model.q, m = model.m;
  const MatrixXd Ap = model.A - model.K * model.C;
  const MatrixXd Bp = model.B - model.K * model.D;
  MatrixXd sum = MatrixXd::Zero(q, q);
  VectorXd x(n), next(n);
  MatrixXd U, Y, G, X, E;
  long count = 0;
  for (const Sequence& ep : data.episodes) {
    const Index T = ep.y.rows();
    if (T <= model.l) continue;
    x = window_state(model, ep.u, ep.y, model.l);
    for (Index t0 = model.l; t0 < T; t0 += kBlock) {
      const Index len = std::min(kBlock, T - t0);
      Y = ep.y.middleRows(t0, len).transpose();
      Y.colwise() -= model.y_mean;
      G.noalias() = model.K * Y;
      if (m > 0) {
        U = ep.u.middleRows(t0, len).transpose();
        U.colwise() -= model.u_mean;
        G.noalias() += Bp * U;
      }
      X.resize(n, len);
      for (Index k = 0; k < len; ++k) {
        X.col(k) = x;
        next.noalias() = Ap * x;
        next += G.col(k);
        x.swap(next);
      }
      E = Y;
      E.noalias() -= model.C * X;
      if (m > 0) E.noalias() -= model.D * U;
      sum.noalias() += E * E.transpose();
    }
    count += T - model.l;
  }
  return {count > 0 ? MatrixXd(sum / static_cast<double>(count)) : sum, count};
}

void check_options(const IdentifyOptions& o) {
  if (o.min_lag < 1) throw InputError("min lag must be >= 1, got " + std::to_string(o.min_lag));
  if (o.max_lag != -1 && o.max_lag < o.min_lag) {
    throw InputError("max lag " + std::to_string(o.max_lag) + " is below the min lag " +
                     std::to_string(o.min_lag));
  }
  if (o.max_lag == 0 || o.max_lag < -1) {
    throw InputError("max lag must be >= 1 (or -1 for automatic), got " +
                     std::to_string(o.max_lag));
  }
  if (o.max_lag > 200) throw InputError("max lag must be <= 200, got " + std::to_string(o.max_lag));
  if (o.max_order == 0 || o.max_order < -1) {
    throw InputError("max order must be >= 1 (or -1 for automatic), got " +
                     std::to_string(o.max_order));
  }
  if (!(o.ridge >= 0.0) || !std::isfinite(o.ridge))
    throw InputError("ridge must be a finite number >= 0");
  if (!(o.lag_price >= 0.0) || !std::isfinite(o.lag_price)) {
    throw InputError("lag price must be a finite number >= 0");
  }
}

}  // namespace

double aic_value(double log_det_R, int n, int m, int q, long samples) {
  const double params = static_cast<double>(n) * (2 * q + m) + q * m + q * (q + 1) / 2.0;
  return corrected_aic(log_det_R, params, q, samples);
}

bool enough_data_for_lag(const Dataset& data, int max_lag) {
  if (max_lag < 1) return false;
  const long needed = 2L * 2 * max_lag * (data.inputs() + data.outputs()) + 1;
  return internal::count_windows(data, max_lag) >= needed;
}

int automatic_max_lag(const Dataset& data) {
  int lag = 0;
  while (lag < kAutomaticLagCap && enough_data_for_lag(data, lag + 1)) ++lag;
  return lag;
}

IdentifyResult identify(const Dataset& data, const IdentifyOptions& options) {
  check_options(options);
  const int m = data.inputs(), q = data.outputs();
  if (q < 1) throw InputError("identification needs at least one output");
  if (data.episodes.empty()) throw InputError("no data: the dataset has no episodes");
  const internal::Scaling scaling = internal::channel_scaling(data);

  const int L = options.max_lag > 0 ? options.max_lag : std::max(1, automatic_max_lag(data));
  if (L < options.min_lag) {
    throw InputError("too few samples for min lag " + std::to_string(options.min_lag) + ": " +
                     std::to_string(data.rows()) + " rows; lower the min lag or add data");
  }
  const long windows = internal::count_windows(data, L);
  const long needed = 2L * 2 * L * (m + q) + 1;  // twice the window dimension
  if (windows < needed) {
    throw InputError("too few samples for max lag " + std::to_string(L) + ": " +
                     std::to_string(data.rows()) + " rows give " + std::to_string(windows) +
                     " windows of " + std::to_string(2 * L) + " rows, at least " +
                     std::to_string(needed) + " needed; lower the max lag or add data");
  }
  double log_scale = 0.0;  // log|R| in data units = scaled + 2 sum log s_y
  for (int i = 0; i < q; ++i) log_scale += 2.0 * std::log(scaling.scale(m + i));

  if (options.method == IdentifyMethod::kScan) {
    IdentifyResult result = internal::identify_scan(data, options, scaling, L, log_scale);
    finish(&result, data, scaling);
    return result;
  }
  IdentifyResult result;
  result.max_lag = L;
  // The history length: the order of the ARX model of the past chosen by
  // AIC, on the windows of the largest lag (one sample for every order).
  {
    internal::WindowCovariance wc = internal::window_covariance(data, scaling, L);
    wc.S.diagonal().array() += options.ridge;
    result.lags = arx_lags(wc, m, q, options.min_lag, log_scale);
  }
  int l = options.min_lag;
  double best = std::numeric_limits<double>::infinity();
  for (const LagCandidate& c : result.lags) {
    if (c.aic < best) best = c.aic, l = c.l;
  }
  if (!std::isfinite(best)) {
    throw InputError("no history length has a finite AIC: too little data for the lags tried");
  }
  result.lag_at_cap = l == L && L > options.min_lag;

  // The state at that lag, on every window of 2l rows; every order's
  // model is scored by its own one-step predictor on the samples t >= l.
  internal::WindowCovariance wc = internal::window_covariance(data, scaling, l);
  wc.S.diagonal().array() += options.ridge;
  const LagFit fit = fit_lag(wc, m, q, l, options.max_order, options.closed_loop);
  result.max_order = fit.max_n;
  std::vector<Model> models;
  long scored = 0;
  for (int n = 1; n <= fit.max_n; ++n) {
    Model c = build_model(fit, m, q, n);
    unscale(&c, scaling);
    double ld = std::numeric_limits<double>::infinity(), aic = ld, rho = ld, rho_p = ld;
    if (finite(c)) {
      rho = spectral_radius(c.A);
      rho_p = spectral_radius(c.A - c.K * c.C);
      // An unstable predictor's innovations grow without bound: no AIC.
      if (rho_p < 1.0) {
        const OwnInnovations own = own_innovations(c, data);
        scored = own.samples;
        // The ridge's variance on every output direction, as in the window
        // covariance: an output that is an exact copy of another keeps a
        // bounded log|R| instead of rounding noise.
        MatrixXd R = own.covariance;
        R.diagonal().array() += options.ridge * scaling.scale.tail(q).array().square();
        ld = log_det_spd(R);
        aic = aic_value(ld, n, m, q, own.samples);
      }
    }
    c.log_det_R = ld;
    c.aic = aic;
    result.candidates.push_back({l, n, ld, aic, rho, rho_p});
    models.push_back(std::move(c));
  }
  // The order: lowest AIC among the stable candidates (or among all when
  // none is stable and stability is not required).
  auto pick = [&](bool stable_only) {
    int chosen = -1;
    double low = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < result.candidates.size(); ++i) {
      const Candidate& c = result.candidates[i];
      if (std::isfinite(c.aic) && (!stable_only || c.stable()) && c.aic < low) {
        low = c.aic, chosen = static_cast<int>(i);
      }
    }
    return chosen;
  };
  int index = pick(options.require_stable);
  if (index < 0 && options.require_stable) index = pick(false);
  if (index < 0) {
    throw InputError("no candidate model has a finite AIC: too little data for the orders tried");
  }
  const int n = result.candidates[static_cast<std::size_t>(index)].n;
  result.order_at_cap = n == fit.max_n && fit.max_n > 1;
  result.samples = scored;
  result.model = std::move(models[static_cast<std::size_t>(index)]);
  result.canonical_correlations.assign(fit.correlations.data(),
                                       fit.correlations.data() + fit.correlations.size());
  finish(&result, data, scaling);
  return result;
}

}  // namespace cvarl::sysid
