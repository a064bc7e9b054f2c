#include "cvarl/sysid/estimator.h"

#include <cmath>
#include <limits>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/sysid/initial_state.h"

namespace cvarl::sysid {

OnlineEstimator::OnlineEstimator(const Model& model) : model_(model) { reset(); }

void OnlineEstimator::reset() {
  x_ = Eigen::VectorXd::Zero(model_.n);
  s_ = Eigen::VectorXd::Zero(model_.n);
  y_ = Eigen::VectorXd::Zero(model_.q);
  du_ = Eigen::VectorXd::Zero(model_.m);
  e_ = Eigen::VectorXd::Zero(model_.q);
  next_ = Eigen::VectorXd::Zero(model_.n);
  ax_ = Eigen::VectorXd::Zero(model_.n);
  have_y_ = false;
  steps_ = 0;
  past_u_.clear();
  past_y_.clear();
}

const Eigen::VectorXd& OnlineEstimator::observe(const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (y.size() != model_.q) {
    throw InputError("OnlineEstimator::observe: expected " + std::to_string(model_.q) +
                     " outputs, got " + std::to_string(y.size()));
  }
  y_ = y;
  have_y_ = true;
  // The same sums, in the same order, that commit() would form again: Eigen
  // assigns a - b - P as a - b, then -= P, and P + Q as P, then += Q.
  e_.noalias() = y_ - model_.y_mean - model_.C * x_;
  ax_.noalias() = model_.A * x_;
  s_ = ax_;
  s_.noalias() += model_.K * e_;
  return s_;
}

void OnlineEstimator::commit(const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (u.size() != model_.m) {
    throw InputError("OnlineEstimator::commit: expected " + std::to_string(model_.m) +
                     " inputs, got " + std::to_string(u.size()));
  }
  if (!have_y_) throw InputError("OnlineEstimator::commit: called before observe");
  have_y_ = false;
  // x is unchanged since observe(): its e_ = y - y_mean - C x and ax_ = A x
  // stand, so the sums go on from them (bit for bit the full expressions).
  du_ = u - model_.u_mean;
  e_.noalias() -= model_.D * du_;
  next_ = ax_;
  next_.noalias() += model_.B * du_;
  next_.noalias() += model_.K * e_;

  if (steps_ < model_.l) {  // later pairs are never read: the window starts once
    past_u_.push_front(du_);
    past_y_.push_front(y_ - model_.y_mean);
  }
  ++steps_;
  if (steps_ < model_.l) {
    x_.setZero();
  } else if (steps_ == model_.l) {
    const Eigen::Index m = model_.m, q = model_.q, l = model_.l;
    Eigen::VectorXd p(l * (m + q));
    for (Eigen::Index i = 0; i < l; ++i) {
      p.segment(i * m, m) = past_u_[static_cast<std::size_t>(i)];
      p.segment(l * m + i * q, q) = past_y_[static_cast<std::size_t>(i)];
    }
    x_.noalias() = model_.state_map * p;
  } else {
    x_.swap(next_);
  }
}

Eigen::VectorXd OnlineEstimator::ahead(const std::vector<Eigen::VectorXd>& pending) const {
  if (!have_y_) throw InputError("OnlineEstimator::ahead: called before observe");
  if (pending.empty()) return s_;
  for (const Eigen::VectorXd& u : pending) {
    if (u.size() != model_.m) {
      throw InputError("OnlineEstimator::ahead: expected " + std::to_string(model_.m) +
                       " inputs, got " + std::to_string(u.size()));
    }
  }
  // As commit() forms its next state: with vectors only, no B - K D product.
  const Eigen::VectorXd du = pending.front() - model_.u_mean;
  const Eigen::VectorXd d_du = model_.D * du;
  Eigen::VectorXd z = s_;
  z.noalias() += model_.B * du;
  z.noalias() -= model_.K * d_du;
  for (size_t k = 1; k < pending.size(); ++k) {
    Eigen::VectorXd next = model_.A * z;
    next.noalias() += model_.B * (pending[k] - model_.u_mean);
    z.swap(next);
  }
  return model_.A * z;
}

namespace {

// Per-output 100 (1 - |y - y_hat| / |y - mean y|) from the squared errors and
// the spread about the mean; NaN for an output that is constant.
std::vector<double> fit_percent(const Eigen::VectorXd& squared_error,
                                const Eigen::VectorXd& spread) {
  std::vector<double> fit(static_cast<std::size_t>(spread.size()));
  for (Eigen::Index j = 0; j < spread.size(); ++j) {
    fit[static_cast<std::size_t>(j)] =
        spread(j) > 0 ? 100.0 * (1.0 - std::sqrt(squared_error(j)) / std::sqrt(spread(j)))
                      : std::numeric_limits<double>::quiet_NaN();
  }
  return fit;
}

double mean_of(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

}  // namespace

PredictionErrors evaluate(const Model& model, const Dataset& data) {
  if (data.inputs() != model.m || data.outputs() != model.q) {
    throw InputError("the data have " + std::to_string(data.inputs()) + " inputs and " +
                     std::to_string(data.outputs()) + " outputs, the model " +
                     std::to_string(model.m) + " and " + std::to_string(model.q));
  }
  const Eigen::Index m = model.m, q = model.q;
  std::vector<const Sequence*> scored;
  for (const auto& e : data.episodes) {
    if (e.y.rows() > model.l) scored.push_back(&e);
  }
  if (scored.empty()) {
    throw InputError("no episode is longer than the model's lag l = " + std::to_string(model.l));
  }
  // The mean of the scored outputs first, then the squares about it.
  long samples = 0;
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(q);
  for (const Sequence* e : scored) {
    mean += e->y.colwise().sum();
    samples += e->y.rows();
  }
  mean /= static_cast<double>(samples);

  Eigen::VectorXd spread = Eigen::VectorXd::Zero(q);
  for (const Sequence* e : scored) {
    spread += (e->y.rowwise() - mean).colwise().squaredNorm().transpose();
  }
  // Each output weighs by the inverse of its standard deviation in the
  // initial states' least squares (a constant output not at all), so the
  // starts do not depend on the outputs' units.
  Eigen::VectorXd weights(q);
  for (Eigen::Index j = 0; j < q; ++j) {
    weights(j) = spread(j) > 0 ? 1.0 / std::sqrt(spread(j) / static_cast<double>(samples)) : 0.0;
  }

  const Model predictor = one_step_predictor(model);
  Eigen::VectorXd one = Eigen::VectorXd::Zero(q), free = Eigen::VectorXd::Zero(q);
  for (const Sequence* e : scored) {
    Eigen::MatrixXd uy(e->y.rows(), m + q);
    uy.leftCols(m) = e->u;
    uy.rightCols(q) = e->y;
    const Eigen::MatrixXd one_step =
        free_run(predictor, uy, initial_state(predictor, uy, e->y, weights));
    const Eigen::MatrixXd simulated =
        free_run(model, e->u, initial_state(model, e->u, e->y, weights));
    one += (e->y - one_step).colwise().squaredNorm().transpose();
    free += (e->y - simulated).colwise().squaredNorm().transpose();
  }
  PredictionErrors out;
  out.samples = samples;
  const Eigen::VectorXd one_mse = one / static_cast<double>(samples);
  const Eigen::VectorXd free_mse = free / static_cast<double>(samples);
  out.one_step_mse.assign(one_mse.data(), one_mse.data() + q);
  out.free_run_mse.assign(free_mse.data(), free_mse.data() + q);
  out.one_step_total = one_mse.mean();
  out.free_run_total = free_mse.mean();
  out.one_step_fit = fit_percent(one, spread);
  out.free_run_fit = fit_percent(free, spread);
  out.one_step_fit_mean = mean_of(out.one_step_fit);
  out.free_run_fit_mean = mean_of(out.free_run_fit);
  return out;
}

}  // namespace cvarl::sysid
