#include "cvarl/sysid/estimator.h"

#include <string>

#include "cvarl/core/error.h"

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

PredictionErrors evaluate(const Model& model, const Dataset& data) {
  if (data.inputs() != model.m || data.outputs() != model.q) {
    throw InputError("the data have " + std::to_string(data.inputs()) + " inputs and " +
                     std::to_string(data.outputs()) + " outputs, the model " +
                     std::to_string(model.m) + " and " + std::to_string(model.q));
  }
  const Eigen::Index q = model.q;
  Eigen::VectorXd one = Eigen::VectorXd::Zero(q), free = Eigen::VectorXd::Zero(q);
  long scored = 0;
  OnlineEstimator est(model);
  for (const auto& e : data.episodes) {
    const Eigen::Index T = e.y.rows();
    if (T <= model.l) continue;
    est.reset();
    Eigen::VectorXd xf = Eigen::VectorXd::Zero(model.n);
    for (Eigen::Index t = 0; t < T; ++t) {
      const Eigen::VectorXd y = e.y.row(t).transpose();
      // (m = 0: no row block of an empty matrix, whose data pointer is null)
      const Eigen::VectorXd u =
          model.m > 0 ? Eigen::VectorXd(e.u.row(t).transpose()) : Eigen::VectorXd();
      if (t >= model.l) {
        const Eigen::VectorXd du = u - model.u_mean;
        if (t == model.l) xf = window_state(model, e.u, e.y, t);
        const Eigen::VectorXd base = model.D * du + model.y_mean;
        one += (y - model.C * est.state() - base).array().square().matrix();
        free += (y - model.C * xf - base).array().square().matrix();
        xf = model.A * xf + model.B * du;
        ++scored;
      }
      est.observe(y);
      est.commit(u);
    }
  }
  if (scored == 0) {
    throw InputError("no episode is longer than the model's lag l = " + std::to_string(model.l));
  }
  PredictionErrors out;
  out.samples = scored;
  one /= static_cast<double>(scored);
  free /= static_cast<double>(scored);
  out.one_step_mse.assign(one.data(), one.data() + q);
  out.free_run_mse.assign(free.data(), free.data() + q);
  out.one_step_total = one.mean();
  out.free_run_total = free.mean();
  return out;
}

}  // namespace cvarl::sysid
