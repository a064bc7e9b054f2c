#include "cvarl/sysid/estimator.h"

#include <algorithm>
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

// Per-output sums over the scored samples of one kind of prediction: squared
// errors, and the data for the spread about their own mean (two passes: the
// mean first, then the squares about it).
struct ScoredSums {
  Eigen::VectorXd squared_error, output_sum, spread;
  long samples = 0;
  explicit ScoredSums(Eigen::Index q)
      : squared_error(Eigen::VectorXd::Zero(q)),
        output_sum(Eigen::VectorXd::Zero(q)),
        spread(Eigen::VectorXd::Zero(q)) {}
};

// visit(rows `first` .. T-1 of y) for every episode longer than l.
template <typename Visit>
void for_scored_rows(const Model& model, const Dataset& data, Eigen::Index first, Visit visit) {
  for (const auto& e : data.episodes) {
    const Eigen::Index T = e.y.rows();
    if (T > model.l) visit(e.y.bottomRows(T - first));
  }
}

void add_spread(const Model& model, const Dataset& data, Eigen::Index first, ScoredSums* sums) {
  for_scored_rows(model, data, first, [&](const auto& y) {
    sums->output_sum += y.colwise().sum().transpose();
    sums->samples += y.rows();
  });
  const Eigen::RowVectorXd mean = sums->output_sum.transpose() / static_cast<double>(sums->samples);
  for_scored_rows(model, data, first, [&](const auto& y) {
    sums->spread += (y.rowwise() - mean).colwise().squaredNorm().transpose();
  });
}

// 100 (1 - |y - y_hat| / |y - mean y|) per output; NaN for an output that is
// constant over the scored samples.
std::vector<double> fit_percent(const ScoredSums& sums) {
  std::vector<double> fit(static_cast<std::size_t>(sums.spread.size()));
  for (Eigen::Index j = 0; j < sums.spread.size(); ++j) {
    fit[static_cast<std::size_t>(j)] =
        sums.spread(j) > 0
            ? 100.0 * (1.0 - std::sqrt(sums.squared_error(j)) / std::sqrt(sums.spread(j)))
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
  const bool scored = std::any_of(data.episodes.begin(), data.episodes.end(),
                                  [&](const Sequence& e) { return e.y.rows() > model.l; });
  if (!scored) {
    throw InputError("no episode is longer than the model's lag l = " + std::to_string(model.l));
  }
  const Eigen::Index q = model.q;
  ScoredSums one(q), free(q);
  OnlineEstimator est(model);
  for (const auto& e : data.episodes) {
    const Eigen::Index T = e.y.rows();
    if (T <= model.l) continue;
    est.reset();
    for (Eigen::Index t = 0; t < T; ++t) {
      const Eigen::VectorXd y = e.y.row(t).transpose();
      // (m = 0: no row block of an empty matrix, whose data pointer is null)
      const Eigen::VectorXd u =
          model.m > 0 ? Eigen::VectorXd(e.u.row(t).transpose()) : Eigen::VectorXd();
      if (t >= model.l) {
        const Eigen::VectorXd base = model.D * (u - model.u_mean) + model.y_mean;
        one.squared_error += (y - model.C * est.state() - base).array().square().matrix();
      }
      est.observe(y);
      est.commit(u);
    }
    const Eigen::MatrixXd y_hat = free_run(model, e.u, initial_state(model, e.u, e.y));
    free.squared_error += (e.y - y_hat).colwise().squaredNorm().transpose();
  }
  add_spread(model, data, model.l, &one);
  add_spread(model, data, 0, &free);
  PredictionErrors out;
  out.samples = one.samples;
  out.free_run_samples = free.samples;
  const Eigen::VectorXd one_mse = one.squared_error / static_cast<double>(one.samples);
  const Eigen::VectorXd free_mse = free.squared_error / static_cast<double>(free.samples);
  out.one_step_mse.assign(one_mse.data(), one_mse.data() + q);
  out.free_run_mse.assign(free_mse.data(), free_mse.data() + q);
  out.one_step_total = one_mse.mean();
  out.free_run_total = free_mse.mean();
  out.one_step_fit = fit_percent(one);
  out.free_run_fit = fit_percent(free);
  out.one_step_fit_mean = mean_of(out.one_step_fit);
  out.free_run_fit_mean = mean_of(out.free_run_fit);
  return out;
}

}  // namespace cvarl::sysid
