#include "cvarl/sysid/random_system.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

namespace cvarl::sysid {

namespace {

Eigen::MatrixXd gaussian(std::mt19937_64& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd a(rows, cols);
  for (Eigen::Index c = 0; c < cols; ++c)
    for (Eigen::Index r = 0; r < rows; ++r) a(r, c) = normal(rng);
  return a;
}

// "u1", "y3", ...; (snprintf sidesteps a GCC 12 -Wrestrict false positive
// on string concatenation.)
std::string channel_name(char stem, int index) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%c%d", stem, index);
  return buf;
}

}  // namespace

Model random_system(int n, int m, int q, std::uint64_t seed, const RandomSystemOptions& options) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> modulus(options.min_modulus, options.max_modulus);
  std::uniform_real_distribution<double> angle(0.4, 2.6);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::uniform_real_distribution<double> offset(-2.0, 2.0);

  // Real block-diagonal form: 2x2 rotations for complex pairs, signed reals.
  Eigen::MatrixXd blocks = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n;) {
    const double r = modulus(rng);
    if (i + 1 < n && coin(rng) < 0.6) {
      const double th = angle(rng);
      blocks(i, i) = blocks(i + 1, i + 1) = r * std::cos(th);
      blocks(i, i + 1) = r * std::sin(th);
      blocks(i + 1, i) = -r * std::sin(th);
      i += 2;
    } else {
      blocks(i, i) = coin(rng) < 0.5 ? r : -r;
      i += 1;
    }
  }
  const Eigen::MatrixXd Q =
      Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian(rng, n, n)).householderQ();
  Model s;
  s.l = 1;
  s.n = n;
  s.m = m;
  s.q = q;
  s.A = Q * blocks * Q.transpose();
  s.B = gaussian(rng, n, m);
  s.C = gaussian(rng, q, n);
  s.D = 0.5 * gaussian(rng, q, m);
  for (double scale = options.gain;; scale *= 0.7) {
    s.K = scale * gaussian(rng, n, q);
    if (spectral_radius(s.A - s.K * s.C) < 0.95) break;
  }
  const Eigen::MatrixXd G = gaussian(rng, q, q);
  s.R = options.noise * options.noise *
        (0.5 * Eigen::MatrixXd::Identity(q, q) + 0.5 * G * G.transpose() / q);
  s.u_mean = Eigen::VectorXd::NullaryExpr(m, [&] { return offset(rng); });
  s.y_mean = Eigen::VectorXd::NullaryExpr(q, [&] { return offset(rng); });
  s.state_map = Eigen::MatrixXd::Zero(n, m + q);
  for (int i = 0; i < m; ++i) s.input_names.push_back(channel_name('u', i + 1));
  for (int i = 0; i < q; ++i) s.output_names.push_back(channel_name('y', i + 1));
  return s;
}

ClassSystem class_system(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int n = integer(2, 8), m = integer(1, 3), q = integer(1, 5);
  ClassSystem out;
  out.rows = uniform(0.0, 1.0) < 0.5 ? 3000 : 20000;
  out.noise = uniform(0.05, 0.3);

  // Eigenvalues at least 0.1 apart: closer ones are not told apart at these
  // record lengths, so the "true" order would be a matter of convention.
  Eigen::MatrixXd blocks = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::complex<double>> poles;
  auto apart = [&](std::complex<double> z) {
    return std::all_of(poles.begin(), poles.end(),
                       [&](std::complex<double> p) { return std::abs(p - z) >= 0.1; });
  };
  double previous = -1.0;
  for (int i = 0; i < n;) {
    double r = uniform(0.45, 0.95);
    if (previous > 0 && uniform(0.0, 1.0) < 0.5) {
      r = std::clamp(previous + uniform(-0.04, 0.04), 0.45, 0.95);
    }
    if (i + 1 < n && uniform(0.0, 1.0) < 0.5) {
      const double th = uniform(0.2, 2.5);
      const std::complex<double> z = std::polar(r, th);
      if (!apart(z)) continue;
      poles.push_back(z);
      poles.push_back(std::conj(z));
      blocks(i, i) = blocks(i + 1, i + 1) = r * std::cos(th);
      blocks(i, i + 1) = r * std::sin(th);
      blocks(i + 1, i) = -r * std::sin(th);
      i += 2;
    } else {
      const double x = uniform(0.0, 1.0) < 0.5 ? r : -r;
      if (!apart(x)) continue;
      poles.push_back(x);
      blocks(i, i) = x;
      i += 1;
    }
    previous = r;
  }
  const Eigen::MatrixXd Q1 =
      Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian(rng, n, n)).householderQ();
  const Eigen::MatrixXd Q2 =
      Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian(rng, n, n)).householderQ();
  const Eigen::VectorXd sv = Eigen::VectorXd::NullaryExpr(n, [&] { return uniform(0.5, 2.0); });
  const Eigen::MatrixXd T = Q1 * sv.asDiagonal() * Q2.transpose();
  const Eigen::MatrixXd Tinv = Q2 * sv.cwiseInverse().asDiagonal() * Q1.transpose();

  Model& s = out.system;
  s.l = 1;
  s.n = n;
  s.m = m;
  s.q = q;
  s.A = T * blocks * Tinv;
  s.B = gaussian(rng, n, m);
  s.C = gaussian(rng, q, n);
  s.D = 0.3 * gaussian(rng, q, m);
  const Eigen::MatrixXd G = gaussian(rng, n, q);
  for (double scale = 0.3;; scale *= 0.7) {
    s.K = scale * G;
    if (spectral_radius(s.A - s.K * s.C) < 1.0) break;
  }
  const Eigen::MatrixXd W = gaussian(rng, q, q);
  s.R = out.noise * out.noise *
        (0.5 * Eigen::MatrixXd::Identity(q, q) + 0.5 * W * W.transpose() / q);
  s.u_mean = Eigen::VectorXd::NullaryExpr(m, [&] { return uniform(-2.0, 2.0); });
  s.y_mean = Eigen::VectorXd::NullaryExpr(q, [&] { return uniform(-2.0, 2.0); });
  s.state_map = Eigen::MatrixXd::Zero(n, m + q);
  for (int i = 0; i < m; ++i) s.input_names.push_back(channel_name('u', i + 1));
  for (int i = 0; i < q; ++i) s.output_names.push_back(channel_name('y', i + 1));
  return out;
}

SimulatedRecord simulate_record(const Model& s, int episodes, long rows, std::uint64_t seed) {
  constexpr long kBurnIn = 500;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::MatrixXd Lr = s.R.llt().matrixL();
  SimulatedRecord out;
  Dataset& data = out.data;
  data.input_names = s.input_names;
  data.output_names = s.output_names;
  for (int k = 0; k < episodes; ++k) {
    Sequence seq{Eigen::MatrixXd(rows, s.m), Eigen::MatrixXd(rows, s.q)};
    Eigen::MatrixXd innovations(rows, s.q);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(s.n), u(s.m), z(s.q);
    for (long t = -kBurnIn; t < rows; ++t) {
      for (int i = 0; i < s.m; ++i) u(i) = normal(rng);
      for (int i = 0; i < s.q; ++i) z(i) = normal(rng);
      const Eigen::VectorXd e = Lr * z;
      const Eigen::VectorXd y = s.C * x + s.D * u + e;
      x = s.A * x + s.B * u + s.K * e;
      if (t >= 0) {
        // No row blocks of an input matrix without columns: Eigen would
        // offset its null data pointer (UB that clang's UBSan reports).
        if (s.m > 0) seq.u.row(t) = (u + s.u_mean).transpose();
        seq.y.row(t) = (y + s.y_mean).transpose();
        innovations.row(t) = e.transpose();
      }
    }
    data.episodes.push_back(std::move(seq));
    out.innovations.push_back(std::move(innovations));
  }
  return out;
}

double SimulatedRecord::floor(long skip) const {
  double sum = 0.0;
  long count = 0;
  for (const Eigen::MatrixXd& e : innovations) {
    if (e.rows() <= skip) continue;
    sum += e.bottomRows(e.rows() - skip).squaredNorm();
    count += (e.rows() - skip) * e.cols();
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

Dataset simulate(const Model& s, int episodes, long rows, std::uint64_t seed) {
  return simulate_record(s, episodes, rows, seed).data;
}

std::uint64_t class_seed(int set, int i) {
  return 1000003ULL * static_cast<std::uint64_t>(set) + static_cast<std::uint64_t>(i);
}

Dataset class_training_record(const ClassSystem& c, std::uint64_t seed) {
  return simulate(c.system, 1, c.rows, seed ^ 0xabcdef);
}

SimulatedRecord class_validation_record(const ClassSystem& c, std::uint64_t seed, long rows) {
  return simulate_record(c.system, 1, rows, seed ^ 0x123456);
}

}  // namespace cvarl::sysid
