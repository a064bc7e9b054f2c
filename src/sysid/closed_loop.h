// Internal: the future outputs corrected by a high-order ARX predictor, the
// closed-loop replacement of conditioning on the future inputs
// (docs/sysid.md, "Closed loop").
#pragma once

#include <Eigen/Core>
#include <vector>

#include "window_covariance.h"

namespace cvarl::sysid::internal {

// Covariances of the corrected future
//   f~(t) = [y~(t); ..; y~(t+l-1)],
//   y~(t+k) = y(t+k) - D0 u(t+k) - sum_{i=1..k} G_i w(t+k-i),
// where [D0 G_1 .. G_p] are the coefficients of the ARX model
// y(t) = D0 u(t) + sum_{i=1..p} G_i w(t-i) + e(t) of order p = wc.lag fitted
// on the same windows. f~ = T z is a linear map of the window vector z, so
//   ff = T S T^T (l q x l q) and fp = T S(:, past) (l q x |past|)
// with `past` the indices of the past inside the window.
struct CorrectedFuture {
  Eigen::MatrixXd ff, fp;
};
CorrectedFuture corrected_future(const WindowCovariance& wc, int m, int q, int l,
                                 const std::vector<Eigen::Index>& past);

}  // namespace cvarl::sysid::internal
