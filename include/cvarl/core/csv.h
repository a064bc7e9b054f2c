// Strict numeric CSV tables: one header row of unique column names, then rows
// of finite numbers, all with as many fields as the header. Anything else
// (an empty file, a missing header, NaN or inf, text in a number, an empty
// field, a ragged row) is an InputError whose message names "file:line".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cvarl {

struct CsvTable {
  std::vector<std::string> columns;       // header names, in file order
  std::vector<std::vector<double>> data;  // data[col][row]
  std::string source;                     // the file it came from (for messages)

  // Index of the column called `name`; throws InputError naming the file and
  // the column (and listing the columns there are) when it is absent.
  int column(const std::string& name) const;
  // Number of data rows (0 for an empty table).
  std::size_t rows() const { return data.empty() ? 0 : data.front().size(); }
};

// Reads `path` strictly (see above). Fields may be padded with spaces or tabs;
// lines may end in "\r\n"; trailing blank lines are ignored, a blank line
// between data rows is an error. Reads line by line, so memory is the table
// itself.
CsvTable read_csv(const std::filesystem::path& path);

// Parses CSV text as read_csv does; `source` names it in error messages.
CsvTable parse_csv(const std::string& text, const std::string& source);

}  // namespace cvarl
