#include "cvarl/sysid/dataset.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl::sysid {

long Dataset::rows() const {
  long total = 0;
  for (const auto& e : episodes) total += static_cast<long>(e.y.rows());
  return total;
}

namespace {

Eigen::MatrixXd gather(const CsvTable& table, const std::vector<int>& cols, std::size_t begin,
                       std::size_t end) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(end - begin),
                      static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const auto& column = table.data[static_cast<std::size_t>(cols[c])];
    for (std::size_t r = begin; r < end; ++r) {
      out(static_cast<Eigen::Index>(r - begin), static_cast<Eigen::Index>(c)) = column[r];
    }
  }
  return out;
}

}  // namespace

Dataset dataset_from_csv(const CsvTable& table, const std::vector<std::string>& inputs,
                         const std::vector<std::string>& outputs,
                         const std::string& episode_column) {
  if (outputs.empty()) throw InputError(table.source + ": no output columns given");
  std::unordered_set<std::string> used;
  auto lookup = [&](const std::vector<std::string>& names) {
    std::vector<int> cols;
    for (const auto& name : names) {
      if (!used.insert(name).second) {
        throw InputError(table.source + ": column '" + printable(name) + "' is named twice");
      }
      cols.push_back(table.column(name));
    }
    return cols;
  };
  std::vector<int> in_cols = lookup(inputs);
  std::vector<int> out_cols = lookup(outputs);
  if (!episode_column.empty() && used.count(episode_column) != 0) {
    throw InputError(table.source + ": column '" + printable(episode_column) +
                     "' cannot be both the episode column and a data channel");
  }

  Dataset data;
  data.input_names = inputs;
  data.output_names = outputs;
  const std::size_t rows = table.rows();
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  if (episode_column.empty()) {
    ranges.emplace_back(0, rows);
  } else {
    const auto& ep = table.data[static_cast<std::size_t>(table.column(episode_column))];
    std::size_t start = 0;
    for (std::size_t r = 1; r <= rows; ++r) {
      if (r == rows || ep[r] != ep[r - 1]) {
        ranges.emplace_back(start, r);
        start = r;
      }
    }
  }
  for (auto [begin, end] : ranges) {
    data.episodes.push_back(
        {gather(table, in_cols, begin, end), gather(table, out_cols, begin, end)});
  }
  return data;
}

void split_episodes(const Dataset& data, double fraction, Dataset* first, Dataset* second) {
  first->input_names = second->input_names = data.input_names;
  first->output_names = second->output_names = data.output_names;
  first->episodes.clear();
  second->episodes.clear();
  for (const auto& e : data.episodes) {
    const Eigen::Index rows = e.y.rows();
    const auto cut = static_cast<Eigen::Index>(std::floor(fraction * static_cast<double>(rows)));
    // An input matrix without columns has a null data pointer; no blocks of it.
    const bool inputs = e.u.cols() > 0;
    first->episodes.push_back(
        {inputs ? Eigen::MatrixXd(e.u.topRows(cut)) : Eigen::MatrixXd(cut, 0), e.y.topRows(cut)});
    second->episodes.push_back(
        {inputs ? Eigen::MatrixXd(e.u.bottomRows(rows - cut)) : Eigen::MatrixXd(rows - cut, 0),
         e.y.bottomRows(rows - cut)});
  }
}

}  // namespace cvarl::sysid
