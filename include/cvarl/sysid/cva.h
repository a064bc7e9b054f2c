// CVA (canonical variate analysis) system identification with AIC order
// selection, after Larimore (docs/sysid.md has the formulas).
//
//   Dataset data = dataset_from_csv(read_csv("run.csv"), {"v", "phi"}, {"bx", "by"}, "episode");
//   IdentifyResult r = identify(data, IdentifyOptions{});
//   save_model(r.model, "ball.json");
#pragma once

#include <vector>

#include "cvarl/sysid/dataset.h"
#include "cvarl/sysid/model.h"

namespace cvarl::sysid {

// How l and n are chosen (docs/sysid.md, step 11):
// - kArx: l is the order of the ARX model of the past with the lowest AIC
//   (Larimore), then n the order whose own one-step predictor has the lowest
//   AIC at that l;
// - kScan: every (l, n) on the windows of max_lag, log|R| of the state
//   regression, and l raised while the next lag's best AIC pays lag_price
//   times its state-map coefficients. The experiment's method: its learners
//   are measured on the models it gives (docs/experiments.md).
enum class IdentifyMethod { kArx, kScan };

struct IdentifyOptions {
  IdentifyMethod method = IdentifyMethod::kArx;
  // History lengths l tried (past and future both l): min_lag .. max_lag;
  // max_lag -1 means automatic: the largest lag the data support
  // (enough_data_for_lag), at most 40.
  int min_lag = 1;
  int max_lag = -1;
  // Largest state order tried; -1 means min(l q, 30) at the chosen l.
  int max_order = -1;
  // Tikhonov term added to the diagonal of the window covariance after every
  // channel is scaled to unit variance: keeps every Cholesky factor defined
  // for collinear or rank-deficient data (their directions then carry a
  // variance of `ridge`). Relative to unit variance, so it is unit-free.
  double ridge = 1e-8;
  // kScan only: the price, per state-map coefficient, of one more lag.
  double lag_price = 1.0;
  // Choose only among candidates whose A and A - K C are both stable
  // (spectral radius < 1: bounded free-run and one-step predictions);
  // when no candidate is stable the best unstable one is returned and
  // IdentifyResult::stable() is false.
  bool require_stable = true;
  // Data recorded under output feedback (u(t) depends on past y, with no
  // direct feed-through from y(t)): the future outputs are corrected by the
  // Markov parameters of a high-order ARX predictor instead of being
  // conditioned on the future inputs, which is biased in closed loop
  // (docs/sysid.md, "Closed loop"). Applies to both methods.
  bool closed_loop = false;
};

// One row of the lag table: the ARX model of the past of order l, its
// log|R| (data units) and AIC; the chosen l has the lowest AIC.
struct LagCandidate {
  int l;
  double log_det_R, aic;
};

// One row of the paper's Table 1 at the chosen l: order, log|R| of the
// candidate's own one-step innovations (data units) and AIC = N log|R| + 2 f M.
struct Candidate {
  int l, n;
  double log_det_R, aic;
  double spectral_radius = 0.0;   // of this candidate's A
  double predictor_radius = 0.0;  // of A - K C (the one-step predictor)
  bool stable() const { return spectral_radius < 1.0 && predictor_radius < 1.0; }
};

struct IdentifyResult {
  Model model;                                 // the chosen (l, n)
  std::vector<LagCandidate> lags;              // every l tried, min_lag .. max_lag
  std::vector<Candidate> candidates;           // every n tried at the chosen l
  long samples = 0;                            // N: samples scored for the orders' AIC
  int max_lag = 0;                             // the largest l tried
  int max_order = 0;                           // the largest n tried
  // The criterion's minimum lies on the search bound: a larger bound might
  // choose more (a lag cap of min_lag, or an order cap of 1, is not flagged).
  bool lag_at_cap = false;
  bool order_at_cap = false;
  std::vector<double> canonical_correlations;  // at the chosen l, largest first
  double spectral_radius = 0.0;                // of the chosen A; >= 1 means unstable
  double predictor_radius = 0.0;               // of the chosen A - K C
  bool stable() const { return spectral_radius < 1.0 && predictor_radius < 1.0; }
};

// Identifies the model. Throws InputError for too little data for max_lag, a
// constant channel, non-finite values, bad options, or a result that is not
// finite.
IdentifyResult identify(const Dataset& data, const IdentifyOptions& options);

// The automatic max lag: the largest l <= 40 with enough_data_for_lag (0
// when not even l = 1 fits).
int automatic_max_lag(const Dataset& data);

// Whether `data` has enough windows to search history lengths up to
// max_lag (identify() refuses it otherwise): at least twice the window
// dimension, 4 max_lag (m + q) + 1 windows of 2 max_lag rows.
bool enough_data_for_lag(const Dataset& data, int max_lag);

// AIC of order n with q outputs, m inputs, N samples and log|R| (exact
// formula in docs/sysid.md); +infinity when N is too small for the count of
// parameters.
double aic_value(double log_det_R, int n, int m, int q, long samples);

}  // namespace cvarl::sysid
