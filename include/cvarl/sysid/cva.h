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

struct IdentifyOptions {
  // History lengths tried: l = min_lag .. max_lag (past and future both l).
  int min_lag = 1;
  int max_lag = 10;
  // Largest state order tried; -1 means min(l q, 30) for each l.
  int max_order = -1;
  // Tikhonov term added to the diagonal of the window covariance after every
  // channel is scaled to unit variance: keeps every Cholesky factor defined
  // for collinear or rank-deficient data (their directions then carry a
  // variance of `ridge`). Relative to unit variance, so it is unit-free.
  double ridge = 1e-8;
  // Lag rule: l is raised from min_lag while the best AIC at l+1 beats the
  // best at l by more than lag_price * 2 n (m+q), n the best order at l+1:
  // the AIC price of the n (m+q) state-map coefficients one more lag adds
  // (docs/sysid.md, "Choosing l"). 0 picks the l of the lowest AIC.
  double lag_price = 1.0;
  // Choose only among candidates whose A and A - K C are both stable
  // (spectral radius < 1: bounded free-run and one-step predictions);
  // when no candidate is stable the best unstable one is returned and
  // IdentifyResult::stable() is false.
  bool require_stable = true;
};

// One row of the paper's Table 1: history length, order, log|R| (data units)
// and AIC = N log|R| + 2 f M.
struct Candidate {
  int l, n;
  double log_det_R, aic;
  double spectral_radius = 0.0;   // of this candidate's A
  double predictor_radius = 0.0;  // of A - K C (the one-step predictor)
  bool stable() const { return spectral_radius < 1.0 && predictor_radius < 1.0; }
};

struct IdentifyResult {
  Model model;                                 // the chosen (l, n)
  std::vector<Candidate> candidates;           // every (l, n) tried, by l then n
  long samples = 0;                            // N: windows used (the same for every l)
  std::vector<double> canonical_correlations;  // at the chosen l, largest first
  double spectral_radius = 0.0;                // of the chosen A; >= 1 means unstable
  double predictor_radius = 0.0;               // of the chosen A - K C
  bool stable() const { return spectral_radius < 1.0 && predictor_radius < 1.0; }
};

// Identifies the model. Throws InputError for too little data for max_lag, a
// constant channel, non-finite values, bad options, or a result that is not
// finite.
IdentifyResult identify(const Dataset& data, const IdentifyOptions& options);

// Whether `data` has enough windows to search history lengths up to
// max_lag (identify() refuses it otherwise): at least twice the window
// dimension, 4 max_lag (m + q) + 1 windows of 2 max_lag rows.
bool enough_data_for_lag(const Dataset& data, int max_lag);

// AIC of order n with q outputs, m inputs, N samples and log|R| (exact
// formula in docs/sysid.md); +infinity when N is too small for the count of
// parameters.
double aic_value(double log_det_R, int n, int m, int q, long samples);

}  // namespace cvarl::sysid
