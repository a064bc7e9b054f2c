// Internal: channel scaling and the covariance of stacked data windows,
// accumulated from lagged products so that memory stays O(window^2) beyond
// the data (docs/sysid.md, "Numerics").
#pragma once

#include <Eigen/Core>

#include "cvarl/sysid/dataset.h"

namespace cvarl::sysid::internal {

// Per-channel centring and scale of w = [u; y] (m + q channels).
struct Scaling {
  Eigen::VectorXd mean, scale;
};

// Mean and standard deviation of every channel over all rows of all
// episodes. Throws InputError for a non-finite value, a constant channel or
// mismatched shapes.
Scaling channel_scaling(const Dataset& data);

// Number of windows of 2L rows that fit inside the episodes (T - 2L + 1 for
// every episode of T >= 2L rows).
long count_windows(const Dataset& data, int lag);

// S = (1/N) sum over windows of z z^T, z = [w(t-L); ...; w(t+L-1)] of the
// scaled data w = (x - mean) / scale, for every t in [L, T-L] of every
// episode (no window straddles two). Block (a, b) of size d x d, d = m + q,
// belongs to the window positions a and b (time t - L + a, t - L + b).
struct WindowCovariance {
  Eigen::MatrixXd S;
  long windows = 0;
  int lag = 0;
  int dim = 0;  // d = m + q
};

WindowCovariance window_covariance(const Dataset& data, const Scaling& scaling, int lag);

}  // namespace cvarl::sysid::internal
