// Identification of data recorded under output feedback (docs/sysid.md,
// "Closed loop"): plain CVA conditions on the future inputs, which under
// feedback are correlated with the future noise, so its estimates are
// biased; IdentifyOptions::closed_loop corrects the future by a high-order
// ARX predictor instead. The cases are simulated here with the true
// innovations kept, so every error is judged against the true predictor's
// own error on the same record.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// u(t) = u_mean + r(t) - F (y(t-1) - y_mean), r white with std `reference`.
struct Loop {
  MatrixXd F;
  double reference = 0.2;
};

// One episode of the plant under the loop, after a burn-in of 500 steps,
// with the innovations it drew (the true predictor's errors).
SimulatedRecord simulate_loop(const Model& s, const Loop& loop, long rows, std::uint64_t seed) {
  constexpr long kBurnIn = 500;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const MatrixXd Lr = s.R.llt().matrixL();
  SimulatedRecord out;
  out.data.input_names = s.input_names;
  out.data.output_names = s.output_names;
  Sequence seq{MatrixXd(rows, s.m), MatrixXd(rows, s.q)};
  MatrixXd innovations(rows, s.q);
  VectorXd x = VectorXd::Zero(s.n), u(s.m), z(s.q), y = VectorXd::Zero(s.q);
  for (long t = -kBurnIn; t < rows; ++t) {
    for (int i = 0; i < s.m; ++i) u(i) = loop.reference * normal(rng);
    u.noalias() -= loop.F * y;  // y is still y(t-1)
    for (int i = 0; i < s.q; ++i) z(i) = normal(rng);
    const VectorXd e = Lr * z;
    y = s.C * x + s.D * u + e;
    x = s.A * x + s.B * u + s.K * e;
    if (t >= 0) {
      seq.u.row(t) = (u + s.u_mean).transpose();
      seq.y.row(t) = (y + s.y_mean).transpose();
      innovations.row(t) = e.transpose();
    }
  }
  out.data.episodes.push_back(std::move(seq));
  out.innovations.push_back(std::move(innovations));
  return out;
}

// Spectral radius of the loop: the state [x(t); y(t-1)] runs on
// [A, -B F; C, -D F].
double loop_radius(const Model& s, const MatrixXd& F) {
  MatrixXd M(s.n + s.q, s.n + s.q);
  M << s.A, -s.B * F, s.C, -s.D * F;
  return spectral_radius(M);
}

// The strongest feedback along a random direction G (|G| = 1): the gain
// f in [-2, 2] of largest size whose loop has a spectral radius <= 0.9.
Loop strong_loop(const Model& s, double reference, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const MatrixXd G = MatrixXd::NullaryExpr(s.m, s.q, [&] { return normal(rng); }).normalized();
  double best = 0.0;
  for (int k = -100; k <= 100; ++k) {
    const double f = 0.02 * k;
    if (std::abs(f) > std::abs(best) && loop_radius(s, f * G) <= 0.9) best = f;
  }
  return Loop{best * G, reference};
}

// Largest distance from a true pole to the nearest estimated one.
double pole_error(const MatrixXd& truth, const MatrixXd& estimate) {
  const Eigen::VectorXcd t = Eigen::EigenSolver<MatrixXd>(truth, false).eigenvalues();
  const Eigen::VectorXcd e = Eigen::EigenSolver<MatrixXd>(estimate, false).eigenvalues();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < e.size(); ++j) nearest = std::min(nearest, std::abs(t(i) - e(j)));
    worst = std::max(worst, nearest);
  }
  return worst;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 == 1 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

struct Score {
  int n = 0;
  bool stable = false;
  double pole = 0.0;
  double loop_ratio = 0.0;  // one-step MSE / floor on a fresh record under the same loop
  double open_ratio = 0.0;  // ... on a fresh open-loop record (white unit inputs)
};

Score score(const Model& truth, const Dataset& train, const SimulatedRecord& loop_fresh,
            const SimulatedRecord& open_fresh, bool closed_loop,
            IdentifyMethod method = IdentifyMethod::kArx, int max_lag = -1, int max_order = -1) {
  IdentifyOptions o;
  o.closed_loop = closed_loop;
  o.method = method;
  o.max_lag = max_lag;
  o.max_order = max_order;
  const IdentifyResult r = identify(train, o);
  Score s;
  s.n = r.model.n;
  s.stable = r.stable();
  s.pole = pole_error(truth.A, r.model.A);
  s.loop_ratio = evaluate(r.model, loop_fresh.data).one_step_total / loop_fresh.floor(0);
  s.open_ratio = evaluate(r.model, open_fresh.data).one_step_total / open_fresh.floor(0);
  return s;
}

constexpr long kRows = 100000;
constexpr double kReference = 0.2;

std::vector<double> column(const std::vector<Score>& v, double Score::*f, double shift = 0.0) {
  std::vector<double> out;
  for (const Score& s : v) out.push_back(s.*f - shift);
  return out;
}

// Plants n 2-4, m 1-2, q 1-2 with innovations of std about 1 and K of size
// 0.6, white reference of std 0.2, the strongest feedback of strong_loop.
// Kept: the cases where the feedback carries at least 90 % of the input
// variance (the others are nearly open loop). Each is identified by both
// methods with and without the option; the default method's figures are
// asserted, the scan's at the experiment's bounds (l <= 6, n <= 8) printed.
TEST(ClosedLoop, FeedbackBiasesPlainCvaNotTheClosedLoopOption) {
  std::vector<Score> plain, option, scan_plain, scan_option;
  std::vector<double> sampling;
  int plain_exact = 0, option_exact = 0;
  for (int i = 0; i < 12; ++i) {
    const std::uint64_t seed = 7001 + i;
    RandomSystemOptions ro;
    ro.noise = 1.0;
    ro.gain = 0.6;
    const int n = 2 + i % 3, m = 1 + (i / 3) % 2, q = 1 + (i / 5) % 2;
    const Model s = random_system(n, m, q, seed, ro);
    const Loop loop = strong_loop(s, kReference, seed ^ 0x55);
    const SimulatedRecord train = simulate_loop(s, loop, kRows, seed ^ 0xabc);
    const MatrixXd& U = train.data.episodes[0].u;
    const double input_var = (U.rowwise() - U.colwise().mean()).squaredNorm() / (kRows * m);
    const double share = 1.0 - kReference * kReference / input_var;
    if (share < 0.9) {
      std::printf("case %2d n=%d m=%d q=%d |F| %.2f: feedback share %.2f, skipped\n", i, n, m, q,
                  loop.F.norm(), share);
      continue;
    }
    const SimulatedRecord loop_fresh = simulate_loop(s, loop, 20000, seed ^ 0xdef);
    const SimulatedRecord open_fresh = simulate_record(s, 1, 20000, seed ^ 0x777);
    const Score a = score(s, train.data, loop_fresh, open_fresh, false);
    const Score b = score(s, train.data, loop_fresh, open_fresh, true);
    const Score sa =
        score(s, train.data, loop_fresh, open_fresh, false, IdentifyMethod::kScan, 6, 8);
    const Score sb =
        score(s, train.data, loop_fresh, open_fresh, true, IdentifyMethod::kScan, 6, 8);
    // Sampling error of the plant: only r excites it independently of the
    // noise, so each of the n (m + q) + q m parameters of the input path is
    // known to about var(e) / (N var(r)), and a white unit input turns that
    // into an excess over the floor of about that count / (q N var(r)).
    const double excess = (n * (m + q) + q * m) / (q * kRows * kReference * kReference);
    std::printf(
        "case %2d n=%d m=%d q=%d |F| %.2f share %.3f sampling %.4f\n"
        "   default plain:  n=%2d pole %.4f loop %.4f open %.4f | closed loop: n=%2d pole %.4f "
        "loop %.4f open %.4f\n"
        "   scan l<=6 plain: n=%2d pole %.4f loop %.4f open %.4f | closed loop: n=%2d pole %.4f "
        "loop %.4f open %.4f\n",
        i, n, m, q, loop.F.norm(), share, excess, a.n, a.pole, a.loop_ratio, a.open_ratio, b.n,
        b.pole, b.loop_ratio, b.open_ratio, sa.n, sa.pole, sa.loop_ratio, sa.open_ratio, sb.n,
        sb.pole, sb.loop_ratio, sb.open_ratio);
    EXPECT_TRUE(sa.stable && sb.stable) << "case " << i;
    plain.push_back(a);
    option.push_back(b);
    scan_plain.push_back(sa);
    scan_option.push_back(sb);
    sampling.push_back(excess);
    plain_exact += a.n == n;
    option_exact += b.n == n;
  }
  ASSERT_GE(plain.size(), 6u);
  std::vector<double> plain_rel, option_rel;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    plain_rel.push_back((plain[k].open_ratio - 1.0) / sampling[k]);
    option_rel.push_back((option[k].open_ratio - 1.0) / sampling[k]);
  }
  const double plain_pole = median(column(plain, &Score::pole));
  const double option_pole = median(column(option, &Score::pole));
  const double plain_open = median(column(plain, &Score::open_ratio, 1.0));
  const double option_open = median(column(option, &Score::open_ratio, 1.0));
  std::printf(
      "default method, medians over %zu cases: pole error %.4f plain, %.4f closed loop; "
      "open-loop one-step excess %.4f plain, %.4f closed loop (%.2f and %.2f x the sampling "
      "excess); one-step under the loop %.4f and %.4f; orders exact %d and %d\n",
      plain.size(), plain_pole, option_pole, plain_open, option_open, median(plain_rel),
      median(option_rel), median(column(plain, &Score::loop_ratio)),
      median(column(option, &Score::loop_ratio)), plain_exact, option_exact);
  std::printf(
      "scan at l <= 6, n <= 8, medians: pole error %.4f plain, %.4f closed loop; open-loop "
      "one-step excess %.4f and %.4f; one-step under the loop %.4f and %.4f\n",
      median(column(scan_plain, &Score::pole)), median(column(scan_option, &Score::pole)),
      median(column(scan_plain, &Score::open_ratio, 1.0)),
      median(column(scan_option, &Score::open_ratio, 1.0)),
      median(column(scan_plain, &Score::loop_ratio)),
      median(column(scan_option, &Score::loop_ratio)));
  // The option's plant is within a few times its sampling error, plain
  // CVA's is not; its poles are further off and its orders less often right.
  EXPECT_LE(median(option_rel), 4.0);
  EXPECT_GE(median(plain_rel), 4.0);
  EXPECT_GE(plain_open, 3.0 * option_open);
  EXPECT_GE(plain_pole, 2.0 * option_pole);
  EXPECT_GE(option_exact, plain_exact + 2);
}

// Open-loop data (white inputs, the benchmark class): the option identifies
// them about as well as the default, as the corrected future is consistent
// with or without feedback.
TEST(ClosedLoop, OpenLoopDataStillIdentifyWell) {
  std::vector<double> off, on;
  int exact_off = 0, exact_on = 0;
  for (int i = 0; i < 12; ++i) {
    const std::uint64_t seed = class_seed(1, i);  // set 1 of class_systems_test
    const ClassSystem c = class_system(seed);
    const Dataset train = class_training_record(c, seed);
    const SimulatedRecord fresh = class_validation_record(c, seed, 10000);
    for (bool cl : {false, true}) {
      IdentifyOptions o;
      o.closed_loop = cl;
      const IdentifyResult r = identify(train, o);
      const double ratio = evaluate(r.model, fresh.data).one_step_total / fresh.floor(0);
      (cl ? on : off).push_back(ratio);
      (cl ? exact_on : exact_off) += r.model.n == c.system.n;
      std::printf("class #%2d n=%d m=%d q=%d N=%5ld %s: l=%2d n=%2d one-step/floor %.4f\n", i,
                  c.system.n, c.system.m, c.system.q, c.rows, cl ? "closed loop" : "default    ",
                  r.model.l, r.model.n, ratio);
    }
  }
  const double off_max = *std::max_element(off.begin(), off.end());
  const double on_max = *std::max_element(on.begin(), on.end());
  std::printf(
      "open loop, 12 systems: median %.4f / %.4f, max %.4f / %.4f, exact %d / %d "
      "(default / closed loop)\n",
      median(off), median(on), off_max, on_max, exact_off, exact_on);
  EXPECT_LE(median(on), 1.03);
  EXPECT_LE(on_max, 1.10);
  EXPECT_LE(median(on) - 1.0, 1.5 * (median(off) - 1.0) + 0.002);
  EXPECT_GE(exact_on, exact_off - 1);
}

// A pure time series (m = 0): nothing to feed back, the corrected future is
// the future minus its own predicted part; the same order and error.
TEST(ClosedLoop, TimeSeriesWithoutInputs) {
  const Model s = random_system(3, 0, 2, 41);
  const SimulatedRecord train = simulate_record(s, 1, 8000, 42);
  const SimulatedRecord fresh = simulate_record(s, 1, 8000, 43);
  IdentifyOptions o;
  const IdentifyResult plain = identify(train.data, o);
  o.closed_loop = true;
  const IdentifyResult option = identify(train.data, o);
  const double a = evaluate(plain.model, fresh.data).one_step_total / fresh.floor(0);
  const double b = evaluate(option.model, fresh.data).one_step_total / fresh.floor(0);
  std::printf("time series: n %d / %d, one-step/floor %.4f / %.4f\n", plain.model.n, option.model.n,
              a, b);
  EXPECT_EQ(option.model.n, plain.model.n);
  EXPECT_LT(b, 1.02);
}

}  // namespace
}  // namespace cvarl::sysid
