#include "cvarl/learn/quantiser.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/core/printable.h"
#include "cvarl/core/random.h"

namespace cvarl::learn {

namespace {

using Method = QuantiserOptions::Method;

const char* method_name(Method m) {
  switch (m) {
    case Method::kEqualFrequency:
      return "equal_frequency";
    case Method::kEqualWidth:
      return "equal_width";
    case Method::kKMeans:
      return "kmeans";
  }
  return "equal_frequency";
}

Method method_from(const std::string& s, const std::string& where) {
  if (s == "equal_frequency") return Method::kEqualFrequency;
  if (s == "equal_width") return Method::kEqualWidth;
  if (s == "kmeans") return Method::kKMeans;
  throw InputError(where + ": key 'method': unknown quantiser method \"" + printable(s) +
                   "\" (equal_frequency, equal_width, kmeans)");
}

void check_samples(const Eigen::Ref<const Eigen::MatrixXd>& x, int num_axes) {
  if (x.rows() == 0) throw InputError("quantiser samples: no rows");
  for (Eigen::Index c = 0; c < num_axes; ++c) {
    for (Eigen::Index r = 0; r < x.rows(); ++r) {
      if (!std::isfinite(x(r, c))) {
        throw InputError("quantiser samples: row " + std::to_string(r) + ", column " +
                         std::to_string(c) + " is not finite");
      }
    }
  }
}

int used_axes(const QuantiserOptions& o, int dim) {
  int k = o.num_axes;
  if (k < 0)
    k = (o.method != Method::kKMeans && !o.bins_per_axis.empty())
            ? static_cast<int>(o.bins_per_axis.size())
            : dim;
  if (k < 1 || k > dim) {
    throw InputError("quantiser options: key 'num_axes': " + std::to_string(k) + " is not in [1, " +
                     std::to_string(dim) + "]");
  }
  return k;
}

// Value at quantile position i of a sorted column, as the midpoint between
// neighbours so that both sides of the edge are strictly separated.
double edge_at(const std::vector<double>& sorted, size_t i) {
  return 0.5 * (sorted[i - 1] + sorted[i]);
}

// Increasing edges strictly inside (min, max]: merges ties and drops edges
// that would leave bin 0 empty.
std::vector<double> clean_edges(const std::vector<double>& e, double lo) {
  std::vector<double> out;
  for (double v : e) {
    if (v <= lo) continue;
    if (!out.empty() && v <= out.back()) continue;
    out.push_back(v);
  }
  return out;
}

std::vector<double> fit_axis(std::vector<double> col, int bins, Method m) {
  std::sort(col.begin(), col.end());
  const size_t n = col.size();
  std::vector<double> e;
  if (m == Method::kEqualFrequency) {
    for (int k = 1; k < bins; ++k) {
      size_t i = static_cast<size_t>((static_cast<unsigned long long>(k) * n) /
                                     static_cast<unsigned long long>(bins));
      if (i == 0 || i >= n) continue;
      e.push_back(edge_at(col, i));
    }
  } else {
    auto q = [&](double p) { return col[std::min(n - 1, static_cast<size_t>(p * (n - 1)))]; };
    double lo = q(0.01), hi = q(0.99);
    for (int k = 1; k < bins; ++k) e.push_back(lo + (hi - lo) * k / bins);
  }
  return clean_edges(e, col.front());
}

// k-means++ seeding followed by Lloyd iterations on z-scored data `z`.
Eigen::MatrixXd kmeans(const Eigen::MatrixXd& z, int k, int iterations, std::mt19937_64& rng) {
  const Eigen::Index n = z.rows();
  Eigen::MatrixXd c(k, z.cols());
  c.row(0) = z.row(uniform_int(rng, static_cast<int>(n)));
  Eigen::VectorXd d2 = (z.rowwise() - c.row(0)).rowwise().squaredNorm();
  for (int j = 1; j < k; ++j) {
    double total = d2.sum();
    Eigen::Index pick = 0;
    if (total > 0.0) {
      double u = uniform01(rng) * total;
      double acc = 0.0;
      pick = n - 1;
      for (Eigen::Index i = 0; i < n; ++i) {
        acc += d2(i);
        if (acc > u) {
          pick = i;
          break;
        }
      }
    } else {
      pick = uniform_int(rng, static_cast<int>(n));
    }
    c.row(j) = z.row(pick);
    d2 = d2.cwiseMin((z.rowwise() - c.row(j)).rowwise().squaredNorm());
  }
  std::vector<int> assign(static_cast<size_t>(n), -1);
  Eigen::VectorXd best(n);
  for (int it = 0; it < iterations; ++it) {
    Eigen::MatrixXd dist =
        (-2.0 * z * c.transpose()).rowwise() + c.rowwise().squaredNorm().transpose();
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index a;
      best(i) = dist.row(i).minCoeff(&a);
      if (assign[static_cast<size_t>(i)] != static_cast<int>(a)) {
        assign[static_cast<size_t>(i)] = static_cast<int>(a);
        changed = true;
      }
    }
    if (!changed && it > 0) break;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, z.cols());
    std::vector<int> count(static_cast<size_t>(k), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.row(assign[static_cast<size_t>(i)]) += z.row(i);
      ++count[static_cast<size_t>(assign[static_cast<size_t>(i)])];
    }
    for (int j = 0; j < k; ++j) {
      if (count[static_cast<size_t>(j)] > 0) {
        c.row(j) = sum.row(j) / count[static_cast<size_t>(j)];
      } else {
        // Re-seed an empty cluster at the worst-served sample.
        Eigen::Index far;
        best.maxCoeff(&far);
        c.row(j) = z.row(far);
        best(far) = 0.0;
      }
    }
  }
  return c;
}

}  // namespace

Quantiser Quantiser::fit(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                         const QuantiserOptions& options) {
  if (options.method == Method::kKMeans) {
    throw InputError("quantiser options: key 'method': kmeans needs a random engine");
  }
  std::mt19937_64 unused(0);
  return fit(samples, options, unused);
}

Quantiser Quantiser::fit(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                         const QuantiserOptions& o, std::mt19937_64& rng) {
  const int dim = static_cast<int>(samples.cols());
  if (dim < 1) throw InputError("quantiser samples: no columns");
  const int k = used_axes(o, dim);
  check_samples(samples, k);
  Quantiser q;
  q.method_ = o.method;
  q.input_dim_ = dim;
  q.num_axes_ = k;
  if (o.method == Method::kKMeans) {
    if (o.clusters < 1 || o.clusters > samples.rows()) {
      throw InputError("quantiser options: key 'clusters': must be in [1, number of samples = " +
                       std::to_string(samples.rows()) + "]");
    }
    if (k > 64)
      throw InputError("quantiser options: key 'num_axes': k-means supports at most 64 axes");
    if (o.kmeans_iterations < 1) {
      throw InputError("quantiser options: key 'kmeans_iterations': must be >= 1");
    }
    Eigen::MatrixXd x = samples.leftCols(k);
    q.mean_ = x.colwise().mean().transpose();
    Eigen::MatrixXd centred = x.rowwise() - q.mean_.transpose();
    q.scale_ =
        (centred.colwise().squaredNorm() / static_cast<double>(x.rows())).cwiseSqrt().transpose();
    for (Eigen::Index j = 0; j < q.scale_.size(); ++j) {
      if (!(q.scale_(j) > 1e-12)) q.scale_(j) = 1.0;
    }
    Eigen::MatrixXd z = centred * q.scale_.cwiseInverse().asDiagonal();
    q.centroids_ = kmeans(z, o.clusters, o.kmeans_iterations, rng);
    q.finish_grid();
    return q;
  }
  for (int j = 0; j < k; ++j) {
    int b = j < static_cast<int>(o.bins_per_axis.size()) ? o.bins_per_axis[static_cast<size_t>(j)]
                                                         : o.bins;
    if (b < 1 || b > 1 << 16) {
      throw InputError("quantiser options: key 'bins_per_axis[" + std::to_string(j) +
                       "]': bins must be in [1, 65536]");
    }
    std::vector<double> col(static_cast<size_t>(samples.rows()));
    for (Eigen::Index r = 0; r < samples.rows(); ++r) col[static_cast<size_t>(r)] = samples(r, j);
    std::vector<double> e = fit_axis(std::move(col), b, o.method);
    q.offset_.push_back(static_cast<int>(q.edges_.size()));
    q.edges_.insert(q.edges_.end(), e.begin(), e.end());
  }
  q.offset_.push_back(static_cast<int>(q.edges_.size()));
  q.finish_grid();
  if (q.num_cells_ > o.max_cells) {
    throw InputError("quantiser options: key 'max_cells': the grid has " +
                     std::to_string(q.num_cells_) + " cells, more than " +
                     std::to_string(o.max_cells));
  }
  return q;
}

Quantiser Quantiser::from_edges(int input_dim, const std::vector<std::vector<double>>& edges) {
  if (edges.empty() || static_cast<int>(edges.size()) > input_dim) {
    throw InputError("quantiser: need between 1 and input_dim edge lists");
  }
  Quantiser q;
  q.method_ = Method::kEqualFrequency;
  q.input_dim_ = input_dim;
  q.num_axes_ = static_cast<int>(edges.size());
  for (size_t j = 0; j < edges.size(); ++j) {
    for (size_t i = 0; i < edges[j].size(); ++i) {
      if (!std::isfinite(edges[j][i]) || (i > 0 && !(edges[j][i] > edges[j][i - 1]))) {
        throw InputError("quantiser: key 'edges[" + std::to_string(j) +
                         "]': edges must be finite and strictly increasing");
      }
    }
    q.offset_.push_back(static_cast<int>(q.edges_.size()));
    q.edges_.insert(q.edges_.end(), edges[j].begin(), edges[j].end());
  }
  q.offset_.push_back(static_cast<int>(q.edges_.size()));
  q.finish_grid();
  return q;
}

void Quantiser::finish_grid() {
  if (method_ == Method::kKMeans) {
    num_cells_ = static_cast<int>(centroids_.rows());
    centroid_sqnorm_ = 0.5 * centroids_.rowwise().squaredNorm();
    centroid_rows_.assign(static_cast<size_t>(centroids_.size()), 0.0);
    for (Eigen::Index c = 0; c < centroids_.rows(); ++c) {
      for (Eigen::Index j = 0; j < centroids_.cols(); ++j) {
        centroid_rows_[static_cast<size_t>(c * centroids_.cols() + j)] = centroids_(c, j);
      }
    }
    return;
  }
  stride_.assign(static_cast<size_t>(num_axes_), 1);
  long long cells = 1;
  for (int j = 0; j < num_axes_; ++j) {
    stride_[static_cast<size_t>(j)] = static_cast<int>(cells);
    cells *= bins(j);
    if (cells > std::numeric_limits<int>::max()) {
      throw InputError("quantiser: the grid has more than 2^31 cells");
    }
  }
  num_cells_ = static_cast<int>(cells);
}

int Quantiser::bins(int axis) const {
  if (method_ == Method::kKMeans) return 0;
  return offset_[static_cast<size_t>(axis) + 1] - offset_[static_cast<size_t>(axis)] + 1;
}

std::vector<double> Quantiser::edges(int axis) const {
  if (method_ == Method::kKMeans) return {};
  return {edges_.begin() + offset_[static_cast<size_t>(axis)],
          edges_.begin() + offset_[static_cast<size_t>(axis) + 1]};
}

int Quantiser::bin(int axis, double v) const {
  const double* e = edges_.data() + offset_[static_cast<size_t>(axis)];
  const int ne = offset_[static_cast<size_t>(axis) + 1] - offset_[static_cast<size_t>(axis)];
  int b = 0;
  if (ne <= 16) {
    for (int i = 0; i < ne; ++i) b += v >= e[i];
  } else {
    b = static_cast<int>(std::upper_bound(e, e + ne, v) - e);
    if (std::isnan(v)) b = 0;
  }
  return b;
}

template <typename Read>
int Quantiser::cell_impl(Read read) const {
  if (method_ == Method::kKMeans) {
    // argmin_c |z - c|^2 = argmin_c (|c|^2 / 2 - c.z); ties to the lowest c.
    const int k = num_axes_;
    double z[64];
    for (int j = 0; j < k; ++j) z[j] = (read(j) - mean_(j)) / scale_(j);
    int best = 0;
    double best_score = std::numeric_limits<double>::infinity();
    const double* row = centroid_rows_.data();
    for (Eigen::Index c = 0; c < centroids_.rows(); ++c, row += k) {
      double s = centroid_sqnorm_(c);
      for (int j = 0; j < k; ++j) s -= row[j] * z[j];
      if (s < best_score) {
        best_score = s;
        best = static_cast<int>(c);
      }
    }
    return best;
  }
  int cell = 0;
  for (int j = 0; j < num_axes_; ++j) cell += bin(j, read(j)) * stride_[static_cast<size_t>(j)];
  return cell;
}

int Quantiser::cell(const double* x) const {
  return cell_impl([x](int j) { return x[j]; });
}

int Quantiser::cell(const double* x, const int* index) const {
  return cell_impl([x, index](int j) { return x[index[j]]; });
}

int Quantiser::cell(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != input_dim_) {
    throw InputError("quantiser: state has " + std::to_string(x.size()) + " dimensions, expected " +
                     std::to_string(input_dim_));
  }
  return cell(x.data());
}

nlohmann::json Quantiser::to_json(const std::string& where) const {
  nlohmann::json j = {{"format", "cvarl.quantiser"},
                      {"version", 1},
                      {"method", method_name(method_)},
                      {"input_dim", input_dim_},
                      {"num_axes", num_axes_}};
  if (method_ == Method::kKMeans) {
    nlohmann::json mean = nlohmann::json::array(), scale = nlohmann::json::array(),
                   cents = nlohmann::json::array();
    for (int a = 0; a < num_axes_; ++a) {
      require_finite_for_write(mean_(a), where, "mean");
      require_finite_for_write(scale_(a), where, "scale");
      mean.push_back(mean_(a));
      scale.push_back(scale_(a));
    }
    for (Eigen::Index c = 0; c < centroids_.rows(); ++c) {
      nlohmann::json row = nlohmann::json::array();
      for (int a = 0; a < num_axes_; ++a) {
        require_finite_for_write(centroids_(c, a), where, "centroids");
        row.push_back(centroids_(c, a));
      }
      cents.push_back(std::move(row));
    }
    j["mean"] = std::move(mean);
    j["scale"] = std::move(scale);
    j["centroids"] = std::move(cents);
  } else {
    nlohmann::json all = nlohmann::json::array();
    for (int a = 0; a < num_axes_; ++a) all.push_back(edges(a));
    j["edges"] = std::move(all);
  }
  return j;
}

Quantiser Quantiser::from_json(const nlohmann::json& j, const std::string& where) {
  expect_format(j, where, "cvarl.quantiser", 1);
  Method m = method_from(string_in(member(j, where, "method"), where, "method"), where);
  int dim = static_cast<int>(integer_in(member(j, where, "input_dim"), where, "input_dim", 1,
                                        std::numeric_limits<int>::max()));
  int k = static_cast<int>(integer_in(member(j, where, "num_axes"), where, "num_axes", 1, dim));
  if (m == Method::kKMeans) {
    if (k > 64) throw InputError(where + ": key 'num_axes': k-means supports at most 64 axes");
    Quantiser q;
    q.method_ = m;
    q.input_dim_ = dim;
    q.num_axes_ = k;
    std::vector<double> mean = finite_vector(member(j, where, "mean"), where, "mean");
    std::vector<double> scale = finite_vector(member(j, where, "scale"), where, "scale");
    if (mean.size() != static_cast<size_t>(k) || scale.size() != static_cast<size_t>(k)) {
      throw InputError(where + ": key 'mean': mean and scale need num_axes entries");
    }
    for (double s : scale) {
      if (!(s > 0.0)) throw InputError(where + ": key 'scale': entries must be positive");
    }
    q.mean_ = Eigen::Map<Eigen::VectorXd>(mean.data(), k);
    q.scale_ = Eigen::Map<Eigen::VectorXd>(scale.data(), k);
    const nlohmann::json& cents = member(j, where, "centroids");
    if (!cents.is_array() || cents.empty()) {
      throw InputError(where + ": key 'centroids': expected a non-empty array");
    }
    q.centroids_.resize(static_cast<Eigen::Index>(cents.size()), k);
    for (size_t c = 0; c < cents.size(); ++c) {
      std::string key = "centroids[" + std::to_string(c) + "]";
      std::vector<double> row = finite_vector(cents[c], where, key);
      if (row.size() != static_cast<size_t>(k)) {
        throw InputError(where + ": key '" + key + "': expected num_axes numbers");
      }
      for (int a = 0; a < k; ++a)
        q.centroids_(static_cast<Eigen::Index>(c), a) = row[static_cast<size_t>(a)];
    }
    q.finish_grid();
    return q;
  }
  const nlohmann::json& all = member(j, where, "edges");
  if (!all.is_array() || all.size() != static_cast<size_t>(k)) {
    throw InputError(where + ": key 'edges': expected num_axes = " + std::to_string(k) + " lists");
  }
  std::vector<std::vector<double>> e;
  for (size_t a = 0; a < all.size(); ++a) {
    e.push_back(finite_vector(all[a], where, "edges[" + std::to_string(a) + "]"));
  }
  Quantiser q;
  try {
    q = from_edges(dim, e);
  } catch (const InputError& err) {
    throw InputError(where + ": " + err.what());
  }
  q.method_ = m;
  return q;
}

void Quantiser::save(const std::filesystem::path& path) const {
  write_file_atomic(path, to_json(path.string()).dump() + "\n");
}

Quantiser Quantiser::load(const std::filesystem::path& path) {
  const std::string where = path.string();
  return from_json(parse_json(read_text_file(path), where), where);
}

namespace {
template <typename M>
bool same(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.size() == 0 || a == b);
}
}  // namespace

bool operator==(const Quantiser& a, const Quantiser& b) {
  return a.method_ == b.method_ && a.input_dim_ == b.input_dim_ && a.num_axes_ == b.num_axes_ &&
         a.edges_ == b.edges_ && a.offset_ == b.offset_ && same(a.centroids_, b.centroids_) &&
         same(a.mean_, b.mean_) && same(a.scale_, b.scale_);
}

}  // namespace cvarl::learn
