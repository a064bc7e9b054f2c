// The scan method of identification (docs/sysid.md, "The algorithm, step by step": the scan method).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "cva_parts.h"
#include "cvarl/core/error.h"

namespace cvarl::sysid::internal {

namespace {

// The state regression's log|R_n| for n = 1 .. max_n (scaled units), from
// one Cholesky of cov([u(t); x_1..x_max]): the factor of a leading block is
// the leading block of the factor.
std::vector<double> regression_log_dets(const LagFit& fit, int m, int q) {
  const Eigen::Index cap = fit.max_n, nz = m + cap;
  const auto Lz = cholesky(fit.big.topLeftCorner(nz, nz), "the state-input covariance");
  const Eigen::MatrixXd G = Lz.matrixL().solve(fit.big.block(0, m + 2 * cap, nz, q));
  const Eigen::MatrixXd Syy = fit.big.bottomRightCorner(q, q);
  std::vector<double> out;
  for (Eigen::Index n = 1; n <= cap; ++n) {
    const auto Gn = G.topRows(m + n);
    out.push_back(log_det_spd(Syy - Gn.transpose() * Gn));
  }
  return out;
}

}  // namespace

// The scan method: every (l, n) for l = min_lag .. L on the windows of lag
// L, log|R_n| of the state regression (step 7), and the lag-price rule
// (docs/sysid.md, "The algorithm, step by step": the scan method).
IdentifyResult identify_scan(const Dataset& data, const IdentifyOptions& options,
                             const internal::Scaling& scaling, int L, double log_scale) {
  const int m = data.inputs(), q = data.outputs();
  internal::WindowCovariance wc = internal::window_covariance(data, scaling, L);
  wc.S.diagonal().array() += options.ridge;
  IdentifyResult result;
  result.max_lag = L;
  result.samples = wc.windows;
  std::vector<LagFit> fits;
  std::vector<std::vector<double>> log_dets;  // per lag, per order
  for (int l = options.min_lag; l <= L; ++l) {
    fits.push_back(fit_lag(wc, m, q, l, options.max_order, options.closed_loop));
    const LagFit& fit = fits.back();
    log_dets.push_back(regression_log_dets(fit, m, q));
    for (int n = 1; n <= fit.max_n; ++n) {
      const double ld = log_dets.back()[static_cast<std::size_t>(n - 1)] + log_scale;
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
  model.log_det_R = log_dets[pick][static_cast<std::size_t>(n - 1)] + log_scale;
  model.aic = aic_value(model.log_det_R, n, m, q, wc.windows);
  result.canonical_correlations.assign(fit.correlations.data(),
                                       fit.correlations.data() + fit.correlations.size());
  result.model = std::move(model);
  return result;
}

}  // namespace cvarl::sysid::internal
