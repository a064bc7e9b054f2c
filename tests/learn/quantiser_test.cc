// Quantiser: equal-frequency bins, cell ranges and determinism, leading
// axes, ties, k-means nearest-centroid lookups, and the JSON round trip.
#include "cvarl/learn/quantiser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <set>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/random.h"

namespace cvarl::learn {
namespace {

namespace fs = std::filesystem;

// Standard normal by Box-Muller on the platform-independent uniform.
double normal(std::mt19937_64& rng) {
  double u1 = 1.0 - uniform01(rng);
  double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Skewed, differently scaled columns, like CVA state components.
Eigen::MatrixXd samples(int n, int d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd x(n, d);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < d; ++c) {
      double z = normal(rng);
      x(r, c) = (c % 2 == 0) ? std::pow(10.0, c - 1) * z : std::exp(z) - 1.0;
    }
  }
  return x;
}

TEST(Quantiser, EqualFrequencyBinsHoldEqualShares) {
  const int n = 20000, bins = 5;
  Eigen::MatrixXd fit_data = samples(n, 1, 1);
  QuantiserOptions o;
  o.bins = bins;
  Quantiser q = Quantiser::fit(fit_data, o);
  ASSERT_EQ(q.num_cells(), bins);
  // On the fitting data, continuous values: exactly n / bins each.
  std::vector<int> count(bins, 0);
  for (int r = 0; r < n; ++r) ++count[static_cast<size_t>(q.cell(&fit_data(r, 0)))];
  for (int b = 0; b < bins; ++b) EXPECT_EQ(count[static_cast<size_t>(b)], n / bins);
  // On fresh data: binomial(n, 1/bins) plus the edges' own sampling error
  // (about as large again), so 5 sigma of twice the binomial variance.
  Eigen::MatrixXd fresh = samples(n, 1, 2);
  std::fill(count.begin(), count.end(), 0);
  for (int r = 0; r < n; ++r) ++count[static_cast<size_t>(q.cell(&fresh(r, 0)))];
  const double p = 1.0 / bins;
  const double bound = 5.0 * std::sqrt(2.0 * n * p * (1.0 - p));
  for (int b = 0; b < bins; ++b) {
    EXPECT_LT(std::abs(count[static_cast<size_t>(b)] - n * p), bound) << "bin " << b;
  }
}

TEST(Quantiser, CellsAreInRangeAndDeterministic) {
  Eigen::MatrixXd x = samples(5000, 4, 3);
  QuantiserOptions o;
  o.bins_per_axis = {5, 4, 3, 2};
  Quantiser q1 = Quantiser::fit(x, o);
  Quantiser q2 = Quantiser::fit(x, o);
  EXPECT_EQ(q1.num_cells(), 5 * 4 * 3 * 2);
  EXPECT_EQ(q1.num_axes(), 4);
  EXPECT_TRUE(q1 == q2);
  std::set<int> seen;
  Eigen::MatrixXd y = samples(5000, 4, 4) * 3.0;  // wider than the fit data
  for (int r = 0; r < y.rows(); ++r) {
    Eigen::VectorXd v = y.row(r).transpose();
    int c = q1.cell(v);
    ASSERT_GE(c, 0);
    ASSERT_LT(c, q1.num_cells());
    EXPECT_EQ(c, q2.cell(v.data()));
    // Mixed radix, axis 0 fastest.
    int expect =
        q1.bin(0, v(0)) + 5 * (q1.bin(1, v(1)) + 4 * (q1.bin(2, v(2)) + 3 * q1.bin(3, v(3))));
    EXPECT_EQ(c, expect);
    seen.insert(c);
  }
  EXPECT_EQ(static_cast<int>(seen.size()), q1.num_cells());
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(q1.cell(wrong), InputError);
}

TEST(Quantiser, OnlyTheLeadingAxesAreRead) {
  Eigen::MatrixXd x = samples(2000, 4, 5);
  QuantiserOptions o;
  o.bins = 4;
  o.num_axes = 2;
  Quantiser q = Quantiser::fit(x, o);
  EXPECT_EQ(q.num_cells(), 16);
  EXPECT_EQ(q.input_dim(), 4);
  double a[4] = {0.3, -0.2, 100.0, -100.0};
  double b[4] = {0.3, -0.2, -5.0, 7.0};
  EXPECT_EQ(q.cell(a), q.cell(b));
  // Gathered reads: x[index[j]] is the j-th input.
  double full[6] = {9.0, -0.2, 9.0, 0.3, 9.0, 9.0};
  int index[2] = {3, 1};
  EXPECT_EQ(q.cell(full, index), q.cell(a));
}

TEST(Quantiser, TiedValuesMergeBinsAndNonFiniteInputsHaveAFixedBin) {
  Eigen::MatrixXd x(1000, 1);
  for (int r = 0; r < 1000; ++r) x(r, 0) = r % 3 == 0 ? 1.0 : 0.0;  // a visibility bit
  QuantiserOptions o;
  o.bins = 4;
  Quantiser q = Quantiser::fit(x, o);
  EXPECT_EQ(q.num_cells(), 2);
  double zero = 0.0, one = 1.0, nan = std::nan(""), inf = INFINITY;
  EXPECT_EQ(q.cell(&zero), 0);
  EXPECT_EQ(q.cell(&one), 1);
  EXPECT_EQ(q.cell(&nan), 0);
  EXPECT_EQ(q.cell(&inf), 1);
  Eigen::MatrixXd bad = samples(10, 2, 6);
  bad(4, 1) = std::nan("");
  EXPECT_THROW(Quantiser::fit(bad, o), InputError);
}

TEST(Quantiser, KMeansCellIsTheNearestCentroid) {
  Eigen::MatrixXd x = samples(3000, 3, 7);
  QuantiserOptions o;
  o.method = QuantiserOptions::Method::kKMeans;
  o.clusters = 20;
  std::mt19937_64 rng(8);
  EXPECT_THROW(Quantiser::fit(x, o), InputError);  // needs an engine
  Quantiser q = Quantiser::fit(x, o, rng);
  EXPECT_EQ(q.num_cells(), 20);
  Eigen::RowVectorXd mean = x.colwise().mean();
  Eigen::RowVectorXd sd =
      ((x.rowwise() - mean).colwise().squaredNorm() / static_cast<double>(x.rows())).cwiseSqrt();
  std::vector<int> count(20, 0);
  for (int r = 0; r < 500; ++r) {
    Eigen::RowVectorXd z = (x.row(r) - mean).cwiseQuotient(sd);
    Eigen::Index nearest;
    (q.centroids().rowwise() - z).rowwise().squaredNorm().minCoeff(&nearest);
    Eigen::VectorXd v = x.row(r).transpose();
    EXPECT_EQ(q.cell(v), static_cast<int>(nearest));
    ++count[static_cast<size_t>(nearest)];
  }
  int used = 0;
  for (int c : count) used += c > 0;
  EXPECT_GE(used, 15);  // k-means++ spreads the centroids over the data
  std::mt19937_64 rng2(8);
  EXPECT_TRUE(Quantiser::fit(x, o, rng2) == q);  // same seed, same quantiser
}

TEST(Quantiser, JsonRoundTripIsIdentical) {
  fs::path dir = fs::temp_directory_path() / "cvarl_learn_quantiser";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Eigen::MatrixXd x = samples(2000, 5, 9);
  QuantiserOptions grid;
  grid.bins_per_axis = {6, 4, 3};
  QuantiserOptions km;
  km.method = QuantiserOptions::Method::kKMeans;
  km.clusters = 12;
  km.num_axes = 4;
  std::mt19937_64 rng(10);
  for (const Quantiser& q : {Quantiser::fit(x, grid), Quantiser::fit(x, km, rng)}) {
    q.save(dir / "q.json");
    Quantiser back = Quantiser::load(dir / "q.json");
    EXPECT_TRUE(back == q);
    EXPECT_EQ(back.to_json().dump(), q.to_json().dump());
    for (int r = 0; r < 200; ++r) {
      Eigen::VectorXd v = x.row(r).transpose();
      EXPECT_EQ(back.cell(v), q.cell(v));
    }
  }
  write_file_atomic(dir / "bad.json",
                    R"({"format":"cvarl.quantiser","version":1,"method":"equal_frequency",)"
                    R"("input_dim":2,"num_axes":1,"edges":[[0.5,null]]})");
  try {
    Quantiser::load(dir / "bad.json");
    ADD_FAILURE() << "null edge accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("edges[0][1]"), std::string::npos) << e.what();
  }
  write_file_atomic(dir / "bad2.json",
                    R"({"format":"cvarl.quantiser","version":1,"method":"equal_frequency",)"
                    R"("input_dim":2,"num_axes":1,"edges":[[0.5,0.1]]})");
  EXPECT_THROW(Quantiser::load(dir / "bad2.json"), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cvarl::learn
