// CVA identification: covariances of data windows -> canonical variates of
// the past -> state-space regression -> AIC over (l, n). Formulas and the
// reasons for each step are in docs/sysid.md.
#include "cvarl/sysid/cva.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "closed_loop.h"
#include "cvarl/core/error.h"
#include "cvarl/sysid/estimator.h"
#include "window_covariance.h"

namespace cvarl::sysid {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using Indices = std::vector<Index>;

constexpr int kDefaultOrderCap = 30;
// Largest history length an automatic max lag reaches.
constexpr int kAutomaticLagCap = 40;

// Positions of the variables of lag l inside the window vector of max lag L:
// the sample at time t + s, channel c, sits at (s + L) d + c.
struct WindowLayout {
  Index L, d, m, q;
  Index at(Index s, Index c) const { return (s + L) * d + c; }
  // [u(t+s0-1) .. u(t+s0-l), y(t+s0-1) .. y(t+s0-l)]: the past at t + s0.
  Indices past(Index l, Index s0) const {
    Indices idx;
    for (Index i = 1; i <= l; ++i)
      for (Index c = 0; c < m; ++c) idx.push_back(at(s0 - i, c));
    for (Index i = 1; i <= l; ++i)
      for (Index c = 0; c < q; ++c) idx.push_back(at(s0 - i, m + c));
    return idx;
  }
  // [v(t) .. v(t+l-1)] of the inputs (first = 0) or outputs (first = m).
  Indices future(Index l, Index first, Index count) const {
    Indices idx;
    for (Index i = 0; i < l; ++i)
      for (Index c = 0; c < count; ++c) idx.push_back(at(i, first + c));
    return idx;
  }
  Indices now(Index first, Index count) const { return future(1, first, count); }
};

Indices concat(std::initializer_list<Indices> parts) {
  Indices out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

MatrixXd sub(const MatrixXd& S, const Indices& rows, const Indices& cols) { return S(rows, cols); }

Eigen::LLT<MatrixXd> cholesky(const MatrixXd& a, const char* what) {
  Eigen::LLT<MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) {
    throw InputError(std::string("the data are numerically singular (") + what +
                     " is not positive definite); raise the ridge or remove collinear channels");
  }
  return llt;
}

double log_det_spd(const MatrixXd& a) {
  Eigen::LLT<MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

// Everything computed at one history length l, in scaled units.
struct LagFit {
  int l = 0;
  int max_n = 0;
  VectorXd correlations;  // canonical correlations, largest first
  MatrixXd J;             // max_n x l(m+q): canonical variates of the past
  // Covariance of [u(t); x(t); x(t+1); y(t)] with x the max_n variates.
  MatrixXd big;
  std::vector<double> log_det;  // scaled regression log|R_n| for n = 1 .. max_n
};

LagFit fit_lag(const internal::WindowCovariance& wc, int m, int q, int l, int max_order,
               bool closed_loop) {
  const WindowLayout w{wc.lag, wc.dim, m, q};
  const Indices P = w.past(l, 0), P1 = w.past(l, 1);
  const Indices UF = w.future(l, 0, m), F = w.future(l, m, q);
  const Indices Ut = w.now(0, m), Yt = w.now(m, q);
  const MatrixXd& S = wc.S;

  // Conditional (partial) covariances given the future inputs; in closed
  // loop the past and the future corrected by the ARX predictor instead.
  MatrixXd Spp = sub(S, P, P), Sff, Sfp;
  if (closed_loop) {
    internal::CorrectedFuture cf = internal::corrected_future(wc, m, q, l, P);
    Sff = std::move(cf.ff);
    Sfp = std::move(cf.fp);
  } else {
    Sff = sub(S, F, F);
    Sfp = sub(S, F, P);
  }
  if (m > 0 && !closed_loop) {
    const auto Lu = cholesky(sub(S, UF, UF), "the future-input covariance");
    const MatrixXd Wp = Lu.matrixL().solve(sub(S, UF, P));
    const MatrixXd Wf = Lu.matrixL().solve(sub(S, UF, F));
    Spp.noalias() -= Wp.transpose() * Wp;
    Sff.noalias() -= Wf.transpose() * Wf;
    Sfp.noalias() -= Wf.transpose() * Wp;
  }
  const auto Lp = cholesky(Spp, "the past covariance");
  const auto Lf = cholesky(Sff, "the future-output covariance");
  // H = Lf^-1 Sfp Lp^-T: whitened cross-covariance; its singular values are
  // the canonical correlations between the past and the corrected future.
  const MatrixXd T1 = Lf.matrixL().solve(Sfp);
  const MatrixXd H = Lp.matrixL().solve(T1.transpose()).transpose();
  Eigen::BDCSVD<MatrixXd> svd(H, Eigen::ComputeThinV);
  const Index rank = std::min(H.rows(), H.cols());

  LagFit fit;
  fit.l = l;
  fit.correlations = svd.singularValues();
  const Index cap =
      max_order < 0 ? std::min<Index>(rank, kDefaultOrderCap) : std::min<Index>(rank, max_order);
  fit.max_n = static_cast<int>(cap);
  // J = V_n^T Lp^-1, i.e. J^T = Lp^-T V_n.
  fit.J = Lp.matrixU().solve(svd.matrixV().leftCols(cap)).transpose();

  // Covariance of [u(t); x(t); x(t+1); y(t)] = T cov([u(t); p(t); p(t+1); y(t)]) T^T.
  const Indices Z = concat({Ut, P, P1, Yt});
  const MatrixXd Sz = sub(S, Z, Z);
  const Index np = static_cast<Index>(P.size());
  MatrixXd T = MatrixXd::Zero(m + 2 * cap + q, m + 2 * np + q);
  T.topLeftCorner(m, m).setIdentity();
  T.block(m, m, cap, np) = fit.J;
  T.block(m + cap, m + np, cap, np) = fit.J;
  T.bottomRightCorner(q, q).setIdentity();
  fit.big = T * Sz * T.transpose();

  // Regression log|R_n| for every n (the scan method's likelihood) from one
  // Cholesky of cov([u(t); x_1..x_max]): the factor of a leading block is
  // the leading block of the factor.
  const Index nz = m + cap;
  const auto Lz = cholesky(fit.big.topLeftCorner(nz, nz), "the state-input covariance");
  const MatrixXd G = Lz.matrixL().solve(fit.big.block(0, m + 2 * cap, nz, q));
  const MatrixXd Syy = fit.big.bottomRightCorner(q, q);
  for (Index n = 1; n <= cap; ++n) {
    const auto Gn = G.topRows(m + n);
    fit.log_det.push_back(log_det_spd(Syy - Gn.transpose() * Gn));
  }
  return fit;
}

// The innovation-form model of order n at one lag, in scaled units.
Model build_model(const LagFit& fit, int m, int q, int n) {
  const Index cap = fit.max_n;
  Indices x, u, x1, y;
  for (Index i = 0; i < n; ++i) x.push_back(m + i), x1.push_back(m + cap + i);
  for (Index i = 0; i < m; ++i) u.push_back(i);
  for (Index i = 0; i < q; ++i) y.push_back(m + 2 * cap + i);
  const Indices Z = concat({x, u}), Y = concat({x1, y});
  const MatrixXd Szz = sub(fit.big, Z, Z), Syz = sub(fit.big, Y, Z), Syy = sub(fit.big, Y, Y);
  const auto llt = cholesky(Szz, "the state-input covariance");
  const MatrixXd theta = llt.solve(Syz.transpose()).transpose();  // [A B; C D]
  const MatrixXd resid = Syy - theta * Syz.transpose();

  Model model;
  model.l = fit.l;
  model.n = n;
  model.m = m;
  model.q = q;
  model.A = theta.topLeftCorner(n, n);
  model.B = theta.topRightCorner(n, m);
  model.C = theta.bottomLeftCorner(q, n);
  model.D = theta.bottomRightCorner(q, m);
  model.R = resid.bottomRightCorner(q, q);
  const auto Lr = cholesky(model.R, "the innovation covariance");
  // K regresses the state residual on the output residual: K = S_xe R^-1.
  model.K = Lr.solve(resid.topRightCorner(n, q).transpose()).transpose();
  model.state_map = fit.J.topRows(n);
  return model;
}

// Back to data units: u = u_mean + su * u~, y = y_mean + sy * y~.
void unscale(Model* model, const internal::Scaling& s) {
  const Index m = model->m, q = model->q, l = model->l;
  const VectorXd su = s.scale.head(m), sy = s.scale.tail(q);
  model->u_mean = s.mean.head(m);
  model->y_mean = s.mean.tail(q);
  model->B = model->B * su.cwiseInverse().asDiagonal();
  model->C = sy.asDiagonal() * model->C;
  model->D = sy.asDiagonal() * model->D * su.cwiseInverse().asDiagonal();
  model->K = model->K * sy.cwiseInverse().asDiagonal();
  model->R = sy.asDiagonal() * model->R * sy.asDiagonal();
  VectorXd sp(l * (m + q));
  for (Index i = 0; i < l; ++i) {
    sp.segment(i * m, m) = su;
    sp.segment(l * m + i * q, q) = sy;
  }
  model->state_map = model->state_map * sp.cwiseInverse().asDiagonal();
}

bool finite(const Model& m) {
  return m.A.allFinite() && m.B.allFinite() && m.C.allFinite() && m.D.allFinite() &&
         m.K.allFinite() && m.R.allFinite() && m.state_map.allFinite() &&
         std::isfinite(m.log_det_R) && std::isfinite(m.aic);
}

// AIC = N log|R| + 2 f M with Larimore's small-sample factor
// f = N / (N - (M/q + (q+1)/2)); +inf when the denominator is <= 0.
double corrected_aic(double log_det_R, double params, int q, long samples) {
  const double N = static_cast<double>(samples);
  const double denom = N - (params / q + (q + 1) / 2.0);
  if (denom <= 0.0 || !std::isfinite(log_det_R)) return std::numeric_limits<double>::infinity();
  return N * log_det_R + 2.0 * (N / denom) * params;
}

// AIC of the ARX models y(t) = D0 u(t) + sum_{i=1..p} G_i w(t-i) + e(t) for
// p = min_lag .. L on the common windows: one Cholesky of the covariance of
// [u(t); w(t-1); ..; w(t-L)] gives every p (leading blocks).
std::vector<LagCandidate> arx_lags(const internal::WindowCovariance& wc, int m, int q,
                                   int min_lag, double log_scale) {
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

// The scan method: every (l, n) for l = min_lag .. L on the windows of lag
// L, log|R_n| of the state regression (step 7), and the lag-price rule
// (docs/sysid.md, "The scan method").
IdentifyResult identify_scan(const Dataset& data, const IdentifyOptions& options,
                             const internal::Scaling& scaling, int L, double log_scale) {
  const int m = data.inputs(), q = data.outputs();
  internal::WindowCovariance wc = internal::window_covariance(data, scaling, L);
  wc.S.diagonal().array() += options.ridge;
  IdentifyResult result;
  result.max_lag = L;
  result.samples = wc.windows;
  std::vector<LagFit> fits;
  for (int l = options.min_lag; l <= L; ++l) {
    fits.push_back(fit_lag(wc, m, q, l, options.max_order, options.closed_loop));
    const LagFit& fit = fits.back();
    for (int n = 1; n <= fit.max_n; ++n) {
      const double ld = fit.log_det[static_cast<std::size_t>(n - 1)] + log_scale;
      const double aic = aic_value(ld, n, m, q, wc.windows);
      double rho = std::numeric_limits<double>::infinity(), rho_p = rho;
      if (std::isfinite(aic)) {
        const Model c = build_model(fit, m, q, n);
        rho = spectral_radius(c.A);
        rho_p = spectral_radius(c.A - c.K * c.C);
      }
      result.candidates.push_back({l, n, ld, aic, rho, rho_p});
    }
  }
  auto best_per_lag = [&](bool stable_only) {
    std::vector<std::pair<double, int>> best(fits.size(),
                                             {std::numeric_limits<double>::infinity(), 0});
    for (const Candidate& c : result.candidates) {
      auto& b = best[static_cast<std::size_t>(c.l - options.min_lag)];
      if (std::isfinite(c.aic) && (!stable_only || c.stable()) && c.aic < b.first) {
        b = {c.aic, c.n};
      }
    }
    return best;
  };
  auto best = best_per_lag(options.require_stable);
  bool any = std::any_of(best.begin(), best.end(), [](const auto& b) { return b.second > 0; });
  if (!any && options.require_stable) best = best_per_lag(false);
  std::size_t pick = 0;
  while (pick < best.size() && best[pick].second == 0) ++pick;
  if (pick == best.size()) {
    throw InputError("no candidate model has a finite AIC: too little data for the orders tried");
  }
  for (std::size_t next = pick + 1; next < best.size(); ++next) {
    if (best[next].second == 0) continue;
    const double price = options.lag_price * 2.0 * best[next].second * (m + q);
    if (best[next].first < best[pick].first - price) {
      pick = next;
    } else {
      break;
    }
  }
  const LagFit& fit = fits[pick];
  const int n = best[pick].second;
  result.max_order = fit.max_n;
  result.lag_at_cap = fit.l == L && L > options.min_lag;
  result.order_at_cap = n == fit.max_n && fit.max_n > 1;
  Model model = build_model(fit, m, q, n);
  unscale(&model, scaling);
  model.log_det_R = fit.log_det[static_cast<std::size_t>(n - 1)] + log_scale;
  model.aic = aic_value(model.log_det_R, n, m, q, wc.windows);
  result.canonical_correlations.assign(fit.correlations.data(),
                                       fit.correlations.data() + fit.correlations.size());
  result.model = std::move(model);
  return result;
}

// Names, the finiteness check and both spectral radii of the chosen model.
void finish(IdentifyResult* result, const Dataset& data, const internal::Scaling& scaling) {
  Model& model = result->model;
  model.input_names = data.input_names;
  model.output_names = data.output_names;
  if (!finite(model)) {
    const double lo = scaling.scale.minCoeff(), hi = scaling.scale.maxCoeff();
    if (hi / lo > 1e150) {
      throw InputError(fmt::format(
          "identification gave a non-finite model: the channels' spreads ({:.3g} to {:.3g}) are "
          "too far apart for the model's matrices in data units; rescale the data",
          lo, hi));
    }
    throw InputError(
        "identification gave a non-finite model (degenerate data); check for "
        "collinear or nearly constant channels");
  }
  result->spectral_radius = spectral_radius(model.A);
  result->predictor_radius = spectral_radius(model.A - model.K * model.C);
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
    IdentifyResult result = identify_scan(data, options, scaling, L, log_scale);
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
