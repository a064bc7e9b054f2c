// Running a model: the online state estimator a robot uses while it acts, and
// the one-step and free-run prediction errors and fits of a model on data.
#pragma once

#include <Eigen/Core>
#include <deque>
#include <vector>

#include "cvarl/sysid/dataset.h"
#include "cvarl/sysid/model.h"

namespace cvarl::sysid {

// Steady-state Kalman predictor of the innovation-form model, fed one step at
// a time: observe(y(t)), decide u(t), commit(u(t)), next step.
//
// Start-up: until l (u, y) pairs have been committed the state x(t) is 0 (the
// data mean). When exactly l pairs have been committed, x is re-initialised
// from the window formula x(t) = state_map * (p(t) - centring), the CVA
// estimate from the last l pairs; from then on x follows the recursion
// x(t+1) = A x + B (u - u_mean) + K e.
class OnlineEstimator {
 public:
  explicit OnlineEstimator(const Model& model);

  // Trial start: empty history, x = 0.
  void reset();
  // y(t) has just been observed and u(t) not chosen yet. Returns the decision
  // state s(t) = E[x(t+1) | data to t, u(t) = u_mean] = A x(t) + K e(t),
  // e(t) = y(t) - y_mean - C x(t).
  const Eigen::VectorXd& observe(const Eigen::Ref<const Eigen::VectorXd>& y);
  // The action u(t) actually taken: x(t+1) = A x + B (u - u_mean) + K e with
  // e = y - y_mean - C x - D (u - u_mean).
  void commit(const Eigen::Ref<const Eigen::VectorXd>& u);
  // After observe(y(t)): the decision state k = pending.size() periods on,
  // s(t+k) = E[x(t+k+1) | data to t], when the inputs u(t) .. u(t+k-1) are
  // `pending` (oldest first; in data units) and every later innovation is
  // zero: z = s(t) + (B - K D)(u(t) - u_mean), z <- A z + B (u - u_mean) for
  // the later ones, then A z. No pending input gives s(t) itself. The
  // estimator's own state is not changed. Used by a robot that acts on its
  // commands late (experiment/delayed_action_source.h).
  Eigen::VectorXd ahead(const std::vector<Eigen::VectorXd>& pending) const;

  int dim() const { return model_.n; }
  // x(t): the state before y(t) is used (the prior of the current step).
  const Eigen::VectorXd& state() const { return x_; }
  // Pairs committed since reset().
  long steps() const { return steps_; }

 private:
  Model model_;
  Eigen::VectorXd x_, s_, y_;
  // Scratch of the per-step recursion, sized once (no allocation per step):
  // the centred input, the innovation, A x and the next state.
  Eigen::VectorXd du_, e_, ax_, next_;
  bool have_y_ = false;
  long steps_ = 0;
  // The first l centred pairs, newest first; only the window start reads them.
  std::deque<Eigen::VectorXd> past_u_, past_y_;
};

// Per-output mean squared errors and fit percentages, and their means over
// outputs. The fit of an output is 100 (1 - |y - y_hat| / |y - mean y|)
// (2-norms over the scored samples, mean y of those samples): 100 for a
// perfect prediction, 0 for predicting the mean, negative for worse; NaN
// when the output is constant over them.
struct PredictionErrors {
  std::vector<double> one_step_mse, free_run_mse;
  double one_step_total = 0.0, free_run_total = 0.0;
  long samples = 0;  // scored samples: every t of every episode longer than l
  std::vector<double> one_step_fit, free_run_fit;  // percent, per output
  double one_step_fit_mean = 0.0, free_run_fit_mean = 0.0;
};

// Scores every sample t >= 0 of every episode longer than l, each
// prediction from the initial state that fits the episode best
// (initial_state.h), so no score depends on a start-up transient:
// one-step: the steady-state Kalman predictor (the OnlineEstimator's
// recursion, one_step_predictor()) from its least-squares x(0);
// free run (simulation): the output driven by the inputs only (no output
// feedback) from its least-squares x(0).
// Throws InputError if the dataset's channel counts differ from the model's
// or no episode is longer than l. A model whose predictions overflow gives
// non-finite errors (the caller decides what to do with them).
PredictionErrors evaluate(const Model& model, const Dataset& data);

}  // namespace cvarl::sysid
