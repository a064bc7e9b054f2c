// The future outputs corrected by the Markov parameters of a high-order ARX
// predictor (docs/sysid.md, "Closed loop"): under output feedback the future
// inputs are correlated with the future noise, so instead of conditioning on
// them the known part of the future, the effect of u(t..) and y(t..) through
// the predictor, is subtracted.
#include "closed_loop.h"

#include <Eigen/Cholesky>

#include "cvarl/core/error.h"

namespace cvarl::sysid::internal {

CorrectedFuture corrected_future(const WindowCovariance& wc, int m, int q, int l,
                                 const std::vector<Eigen::Index>& past) {
  using Eigen::Index;
  using Eigen::MatrixXd;
  const Index L = wc.lag, d = wc.dim, p = wc.lag;
  // The sample at time t + s, channel c, sits at (s + L) d + c (w = [u; y]).
  auto at = [&](Index s, Index c) { return (s + L) * d + c; };

  // ARX regressors [u(t); w(t-1); ..; w(t-p)] and the regressand y(t).
  std::vector<Index> Z, Y;
  for (Index c = 0; c < m; ++c) Z.push_back(at(0, c));
  for (Index i = 1; i <= p; ++i)
    for (Index c = 0; c < d; ++c) Z.push_back(at(-i, c));
  for (Index c = 0; c < q; ++c) Y.push_back(at(0, m + c));
  const Eigen::LLT<MatrixXd> llt(wc.S(Z, Z));
  if (llt.info() != Eigen::Success) {
    throw InputError(
        "the data are numerically singular (the ARX regressor covariance is not positive "
        "definite); raise the ridge or remove collinear channels");
  }
  // theta = [D0 G_1 .. G_p], q x (m + p d).
  const MatrixXd theta = llt.solve(wc.S(Z, Y)).transpose();

  // T acts on the future part of the window, w(t) .. w(t+l-1) (l d entries):
  // row block k selects y(t+k) and subtracts D0 u(t+k) and G_i w(t+k-i).
  const Index lq = static_cast<Index>(l) * q;
  MatrixXd T = MatrixXd::Zero(lq, static_cast<Index>(l) * d);
  for (Index k = 0; k < l; ++k) {
    T.block(k * q, k * d + m, q, q).setIdentity();
    T.block(k * q, k * d, q, m) -= theta.leftCols(m);
    for (Index i = 1; i <= k; ++i)
      T.block(k * q, (k - i) * d, q, d) -= theta.middleCols(m + (i - 1) * d, d);
  }
  std::vector<Index> future;
  for (Index k = 0; k < l; ++k)
    for (Index c = 0; c < d; ++c) future.push_back(at(k, c));
  CorrectedFuture out;
  const MatrixXd TS = T * wc.S(future, future);
  out.ff = TS * T.transpose();
  out.fp = T * wc.S(future, past);
  return out;
}

}  // namespace cvarl::sysid::internal
