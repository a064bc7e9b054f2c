// The pieces both identification methods share (cva_parts.h).
#include "cva_parts.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "closed_loop.h"
#include "cvarl/core/error.h"

namespace cvarl::sysid::internal {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

Indices concat(std::initializer_list<Indices> parts) {
  Indices out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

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

}  // namespace cvarl::sysid::internal
