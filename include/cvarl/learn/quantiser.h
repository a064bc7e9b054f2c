// Quantiser: maps a continuous state vector to the index of a cell, the
// discrete state of a Q table.
//
// Fitted from samples of the states the robot will see (rows of a matrix),
// by one of three methods:
//
//   kEqualFrequency (default)  per axis, bin edges at the data's quantiles,
//                              so every bin of an axis holds the same share
//                              of the samples; the cell is the tuple of the
//                              axes' bins (a grid). Robust to the very
//                              different scales and skews of CVA state
//                              components, and cheap: a few comparisons per
//                              axis.
//   kEqualWidth                per axis, equal-width bins between the 1st and
//                              99th percentiles (the outer bins take the
//                              tails). The textbook grid, kept for comparison.
//   kKMeans                    vector quantisation: the cells are the Voronoi
//                              regions of `clusters` centroids found by
//                              k-means (k-means++ seeding, Lloyd iterations)
//                              on the z-scored axes. Spends cells where the
//                              data is, at a cost of clusters x axes
//                              multiply-adds per lookup.
//
// Only the first `num_axes` dimensions are read: CVA orders the state by
// canonical correlation, so the leading axes carry most of the predictive
// information, and `bins_per_axis` can give them more bins. Later
// dimensions of the input are ignored.
//
//   QuantiserOptions o;                  // equal frequency, 3 bins per axis
//   o.bins_per_axis = {5, 4, 3, 3};      // 4 leading axes, 180 cells
//   Quantiser qz = Quantiser::fit(samples, o);
//   int s = qz.cell(x.data());           // x: the full state vector
//
// Per-axis bins: an axis with b bins has b - 1 increasing edges; a value v
// falls in bin #{edges <= v}. Edges that coincide (ties in the data, e.g. a
// 0/1 visibility bit) are merged, so an axis can end up with fewer bins than
// asked. NaN falls in bin 0, +inf in the last bin. Cells are numbered
// mixed-radix with axis 0 fastest: cell = b0 + B0 (b1 + B1 (b2 + ...)).
//
// File format (JSON, docs/learning.md):
//   {"format": "cvarl.quantiser", "version": 1, "method": "equal_frequency"
//    | "equal_width" | "kmeans", "input_dim": d, "num_axes": k,
//    per-axis:  "edges": [[...], ...]            (k lists, may be empty)
//    k-means:   "mean": [k], "scale": [k], "centroids": [[k numbers], ...]}
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace cvarl::learn {

struct QuantiserOptions {
  enum class Method { kEqualFrequency, kEqualWidth, kKMeans };
  Method method = Method::kEqualFrequency;

  // Per-axis methods: bins of every axis not covered by bins_per_axis.
  int bins = 3;
  // Per-axis methods: bins of the leading axes (axis j gets bins_per_axis[j]).
  std::vector<int> bins_per_axis;
  // Number of leading input dimensions to quantise; -1 means
  // bins_per_axis.size() when that is given, else all dimensions.
  int num_axes = -1;

  // kKMeans: number of cells, and the number of Lloyd iterations (it stops
  // early when no assignment changes).
  int clusters = 64;
  int kmeans_iterations = 30;

  // Refuse a grid with more cells than this (the Q table would be too big).
  int max_cells = 1 << 22;
};

class Quantiser {
 public:
  Quantiser() = default;

  // Fits a per-axis quantiser (kEqualFrequency or kEqualWidth) to the rows of
  // `samples`. Throws InputError on an empty or non-finite sample, bad
  // options, or kKMeans (which needs the overload with an engine).
  static Quantiser fit(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                       const QuantiserOptions& options);
  // Any method; k-means seeding draws from `rng`.
  static Quantiser fit(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                       const QuantiserOptions& options, std::mt19937_64& rng);

  // A per-axis quantiser with the given edges (one increasing list per
  // leading axis) over inputs of `input_dim` dimensions.
  static Quantiser from_edges(int input_dim, const std::vector<std::vector<double>>& edges);

  int input_dim() const { return input_dim_; }
  int num_axes() const { return num_axes_; }
  int num_cells() const { return num_cells_; }
  QuantiserOptions::Method method() const { return method_; }

  // The cell of the state x (at least num_axes() readable values; the
  // input_dim() convention is the caller's). No allocation.
  int cell(const double* x) const;
  // The cell of the gathered vector (x[index[0]], x[index[1]], ...): used by
  // a Module that reads some dimensions of the full state.
  int cell(const double* x, const int* index) const;
  // Checked form: throws InputError unless x.size() == input_dim().
  int cell(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  // Per-axis methods: the bins of axis j, its edges, and the bin of v.
  int bins(int axis) const;
  std::vector<double> edges(int axis) const;
  int bin(int axis, double v) const;

  // k-means: the centroids in z-scored coordinates (rows), the mean and scale.
  const Eigen::MatrixXd& centroids() const { return centroids_; }

  nlohmann::json to_json(const std::string& where = "quantiser") const;
  static Quantiser from_json(const nlohmann::json& j, const std::string& where = "quantiser");
  void save(const std::filesystem::path& path) const;
  static Quantiser load(const std::filesystem::path& path);

  friend bool operator==(const Quantiser& a, const Quantiser& b);

 private:
  template <typename Read>
  int cell_impl(Read read) const;
  void finish_grid();

  QuantiserOptions::Method method_ = QuantiserOptions::Method::kEqualFrequency;
  int input_dim_ = 0;
  int num_axes_ = 0;
  int num_cells_ = 1;
  // Per-axis: edges of all axes back to back; axis j owns
  // edges_[offset_[j] .. offset_[j + 1]), and its bins stride stride_[j].
  std::vector<double> edges_;
  std::vector<int> offset_;
  std::vector<int> stride_;
  // k-means, in z-scored coordinates: z_j = (x_j - mean_j) / scale_j.
  Eigen::MatrixXd centroids_;  // clusters x num_axes
  Eigen::VectorXd mean_;
  Eigen::VectorXd scale_;
  Eigen::VectorXd centroid_sqnorm_;    // 0.5 |c|^2 per centroid
  std::vector<double> centroid_rows_;  // centroids_, row-major, for lookups
};

}  // namespace cvarl::learn
