#include "window_covariance.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl::sysid::internal {

namespace {

// Rows processed per block when forming lagged products: small enough that a
// block and its 2L - 1 extra rows stay in cache.
constexpr Eigen::Index kChunkRows = 4096;

// Largest output standard deviation whose square (the scale of R in data
// units) stays below the largest double, with room for R~'s entries.
constexpr double kMaxOutputSpread = 1e153;

const std::string& channel_name(const Dataset& data, Eigen::Index c) {
  const auto m = static_cast<Eigen::Index>(data.input_names.size());
  return c < m ? data.input_names[static_cast<std::size_t>(c)]
               : data.output_names[static_cast<std::size_t>(c - m)];
}

// Scaled rows [begin, end) of one episode as a (end - begin) x d matrix.
Eigen::MatrixXd scaled_rows(const Sequence& e, const Scaling& s, Eigen::Index begin,
                            Eigen::Index end) {
  const Eigen::Index m = e.u.cols();
  const Eigen::Index d = m + e.y.cols();
  Eigen::MatrixXd w(end - begin, d);
  if (m > 0) w.leftCols(m) = e.u.middleRows(begin, end - begin);  // (m = 0: null data)
  w.rightCols(d - m) = e.y.middleRows(begin, end - begin);
  w.rowwise() -= s.mean.transpose();
  w.array().rowwise() /= s.scale.transpose().array();
  return w;
}

}  // namespace

Scaling channel_scaling(const Dataset& data) {
  const Eigen::Index m = data.inputs();
  const Eigen::Index q = data.outputs();
  const Eigen::Index d = m + q;
  long rows = 0;
  // Pass 1: shapes, finiteness and each channel's largest magnitude.
  Eigen::VectorXd amax = Eigen::VectorXd::Zero(d);
  for (std::size_t k = 0; k < data.episodes.size(); ++k) {
    const auto& e = data.episodes[k];
    if (e.u.cols() != m || e.y.cols() != q || e.u.rows() != e.y.rows()) {
      throw InputError("episode " + std::to_string(k) + ": expected " + std::to_string(m) +
                       " input and " + std::to_string(q) + " output columns with equal row counts");
    }
    if (!e.u.allFinite() || !e.y.allFinite()) {
      throw InputError("episode " + std::to_string(k) + ": data contain NaN or infinity");
    }
    rows += static_cast<long>(e.y.rows());
    if (e.y.rows() == 0) continue;
    if (m > 0)
      amax.head(m) = amax.head(m).cwiseMax(e.u.cwiseAbs().colwise().maxCoeff().transpose());
    amax.tail(q) = amax.tail(q).cwiseMax(e.y.cwiseAbs().colwise().maxCoeff().transpose());
  }
  if (rows < 2) throw InputError("too few rows: " + std::to_string(rows));
  // Passes 2 and 3 work on x / amax (in [-1, 1]), so that neither the sums
  // overflow for values near 1e300 nor the squares underflow for values near
  // 1e-170 (docs/sysid.md, "Edge cases").
  const Eigen::VectorXd unit = amax.unaryExpr([](double a) { return a > 0 ? a : 1.0; });
  const Eigen::VectorXd inv = unit.cwiseInverse();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(d);
  for (const auto& e : data.episodes) {
    sum.head(m) += (e.u * inv.head(m).asDiagonal()).colwise().sum().transpose();
    sum.tail(q) += (e.y * inv.tail(q).asDiagonal()).colwise().sum().transpose();
  }
  const Eigen::VectorXd mean_z = sum / static_cast<double>(rows);
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(d);
  for (const auto& e : data.episodes) {
    sq.head(m) += ((e.u * inv.head(m).asDiagonal()).rowwise() - mean_z.head(m).transpose())
                      .colwise()
                      .squaredNorm()
                      .transpose();
    sq.tail(q) += ((e.y * inv.tail(q).asDiagonal()).rowwise() - mean_z.tail(q).transpose())
                      .colwise()
                      .squaredNorm()
                      .transpose();
  }
  Scaling s;
  s.mean = mean_z.cwiseProduct(unit);
  s.scale = (sq / static_cast<double>(rows)).cwiseSqrt().cwiseProduct(unit);
  for (Eigen::Index c = 0; c < d; ++c) {
    // A spread below 1e-12 of the level is rounding noise, not a signal.
    if (!(s.scale(c) > 1e-12 * std::abs(s.mean(c))) || s.scale(c) == 0.0) {
      std::ostringstream value;
      value << s.mean(c);
      throw InputError("channel '" + printable(channel_name(data, c)) + "' is constant (value " +
                       value.str() + "): it carries no information");
    }
    // The model holds R = S_y R~ S_y in data units (R~ <= 1 after scaling):
    // an output spread beyond 1e153 would overflow it.
    if (c >= m && s.scale(c) > kMaxOutputSpread) {
      std::ostringstream spread;
      spread << s.scale(c);
      throw InputError("channel '" + printable(channel_name(data, c)) + "' has a spread of " +
                       spread.str() +
                       ", too large for the model's covariances in data units (at most 1e153); "
                       "rescale the data");
    }
  }
  return s;
}

long count_windows(const Dataset& data, int lag) {
  long n = 0;
  for (const auto& e : data.episodes)
    n += std::max<long>(0, static_cast<long>(e.y.rows()) - 2 * lag + 1);
  return n;
}

WindowCovariance window_covariance(const Dataset& data, const Scaling& scaling, int lag) {
  const Eigen::Index d = data.inputs() + data.outputs();
  const Eigen::Index k = 2 * static_cast<Eigen::Index>(lag);  // window length in rows
  WindowCovariance out;
  out.lag = lag;
  out.dim = static_cast<int>(d);
  out.S = Eigen::MatrixXd::Zero(k * d, k * d);
  std::vector<Eigen::MatrixXd> g(static_cast<std::size_t>(k));
  for (const auto& e : data.episodes) {
    const Eigen::Index T = e.y.rows();
    const Eigen::Index nw = T - k + 1;  // windows in this episode
    if (nw <= 0) continue;
    // G_delta = sum_{j=0}^{T-1-delta} w(j+delta) w(j)^T, in row blocks.
    for (auto& gd : g) gd.setZero(d, d);
    for (Eigen::Index j0 = 0; j0 < T; j0 += kChunkRows) {
      const Eigen::Index rows = std::min(kChunkRows, T - j0);
      const Eigen::Index ext = std::min(rows + k - 1, T - j0);
      const Eigen::MatrixXd w = scaled_rows(e, scaling, j0, j0 + ext);
      for (Eigen::Index delta = 0; delta < k; ++delta) {
        const Eigen::Index count = std::min(rows, T - delta - j0);
        if (count <= 0) break;
        g[static_cast<std::size_t>(delta)].noalias() +=
            w.middleRows(delta, count).transpose() * w.topRows(count);
      }
    }
    // Block (a, b), a = b + delta: sum_{j=b}^{b+nw-1} w(j+delta) w(j)^T, i.e.
    // G_delta minus the b head terms and the k-1-a tail terms.
    const Eigen::Index edge = std::min(T, 2 * k);
    const Eigen::MatrixXd head = scaled_rows(e, scaling, 0, edge);
    const Eigen::MatrixXd tail = scaled_rows(e, scaling, T - edge, T);
    auto tail_row = [&](Eigen::Index j) { return tail.row(j - (T - edge)); };
    for (Eigen::Index delta = 0; delta < k; ++delta) {
      const Eigen::Index blocks = k - delta;  // b = 0 .. k-1-delta
      std::vector<Eigen::MatrixXd> tails(static_cast<std::size_t>(blocks));
      Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(d, d);
      for (Eigen::Index b = blocks - 1; b >= 0; --b) {
        tails[static_cast<std::size_t>(b)] = acc;
        if (b > 0) {
          const Eigen::Index j = (b - 1) + nw;  // tail(b-1) = tail(b) + w(j+delta) w(j)^T
          acc.noalias() += tail_row(j + delta).transpose() * tail_row(j);
        }
      }
      Eigen::MatrixXd head_acc = Eigen::MatrixXd::Zero(d, d);
      for (Eigen::Index b = 0; b < blocks; ++b) {
        const Eigen::Index a = b + delta;
        Eigen::MatrixXd block =
            g[static_cast<std::size_t>(delta)] - head_acc - tails[static_cast<std::size_t>(b)];
        out.S.block(a * d, b * d, d, d) += block;
        if (delta > 0) out.S.block(b * d, a * d, d, d) += block.transpose();
        head_acc.noalias() += head.row(b + delta).transpose() * head.row(b);
      }
    }
    out.windows += static_cast<long>(nw);
  }
  if (out.windows > 0) out.S /= static_cast<double>(out.windows);
  return out;
}

}  // namespace cvarl::sysid::internal
