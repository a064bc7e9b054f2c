// Input/output data for identification: one or more independent episodes
// (sequences) of inputs u and outputs y sampled at the same instants.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cvarl/core/csv.h"

namespace cvarl::sysid {

// One episode. Rows are time steps, columns are channels; u and y have the
// same number of rows.
struct Sequence {
  Eigen::MatrixXd u, y;
};

struct Dataset {
  std::vector<std::string> input_names, output_names;
  std::vector<Sequence> episodes;

  int inputs() const { return static_cast<int>(input_names.size()); }
  int outputs() const { return static_cast<int>(output_names.size()); }
  // Total number of samples over all episodes.
  long rows() const;
};

// Picks the named columns of `table` as inputs and outputs. With a non-empty
// `episode_column`, consecutive rows with the same value of that column form
// one episode (a change of value starts the next; values need not be sorted).
// Throws InputError for a missing column, a column named twice, no outputs,
// or a column used both as input/output and as the episode column.
Dataset dataset_from_csv(const CsvTable& table, const std::vector<std::string>& inputs,
                         const std::vector<std::string>& outputs,
                         const std::string& episode_column);

// Splits every episode at the fraction `fraction` of its rows: the first part
// goes to `first`, the rest to `second` (used to fit on 2/3 and judge on 1/3).
void split_episodes(const Dataset& data, double fraction, Dataset* first, Dataset* second);

}  // namespace cvarl::sysid
