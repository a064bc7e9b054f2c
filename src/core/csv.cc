#include "cvarl/core/csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <sstream>
#include <string_view>
#include <unordered_set>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

// Splits one line at commas (no quoting: the format is numeric).
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(trim(line.substr(start)));
      break;
    }
    fields.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
  return fields;
}

std::string where(const std::string& source, std::size_t line) {
  return source + ":" + std::to_string(line) + ": ";
}

double parse_number(std::string_view field, const std::string& source, std::size_t line,
                    const std::string& column) {
  if (field.empty()) {
    throw InputError(where(source, line) + "empty value in column '" + printable(column) + "'");
  }
  std::string_view digits = field;
  if (digits.front() == '+') digits.remove_prefix(1);  // from_chars rejects a leading '+'
  double value = 0.0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    if (ec == std::errc::result_out_of_range && end == digits.data() + digits.size()) {
      throw InputError(where(source, line) + "column '" + printable(column) + "': value '" +
                       printable(field) + "' is out of the range of a double");
    }
    throw InputError(where(source, line) + "column '" + printable(column) + "': '" +
                     printable(field) + "' is not a number");
  }
  if (!std::isfinite(value)) {
    throw InputError(where(source, line) + "column '" + printable(column) +
                     "': non-finite value '" + printable(field) + "'");
  }
  return value;
}

CsvTable parse_stream(std::istream& in, const std::string& source) {
  CsvTable table;
  table.source = source;
  std::string line;
  std::size_t line_no = 0;
  bool have_header = false;
  std::size_t blank_line = 0;  // first blank line seen after the header, 0 if none
  while (std::getline(in, line)) {
    ++line_no;
    std::string_view view = trim(line);
    if (view.empty()) {
      if (!have_header) {
        throw InputError(where(source, line_no) + "expected a header row, found a blank line");
      }
      if (blank_line == 0) blank_line = line_no;
      continue;
    }
    if (blank_line != 0) {
      throw InputError(where(source, blank_line) + "blank line between data rows");
    }
    auto fields = split_fields(view);
    if (!have_header) {
      std::unordered_set<std::string> seen;
      for (auto f : fields) {
        std::string name(f);
        if (name.empty()) throw InputError(where(source, line_no) + "empty column name in header");
        // Names reach JSON files and messages: they must be text.
        if (!valid_utf8(name)) {
          throw InputError(where(source, line_no) + "column name '" + printable(name) +
                           "' is not valid UTF-8");
        }
        if (!seen.insert(name).second) {
          throw InputError(where(source, line_no) + "duplicate column name '" + printable(name) +
                           "'");
        }
        table.columns.push_back(std::move(name));
      }
      table.data.resize(table.columns.size());
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns.size()) {
      throw InputError(where(source, line_no) + "expected " + std::to_string(table.columns.size()) +
                       " fields, found " + std::to_string(fields.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      table.data[c].push_back(parse_number(fields[c], source, line_no, table.columns[c]));
    }
  }
  if (!have_header) throw InputError(source + ": empty file, expected a header row");
  if (table.rows() == 0) throw InputError(source + ": no data rows after the header");
  return table;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] == name) return static_cast<int>(c);
  }
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ",") + c;
  throw InputError(source + ": no column named '" + printable(name) +
                   "' (columns: " + printable(have, 200) + ")");
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string() + ": is a directory, expected a CSV file");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  return parse_stream(in, path.string());
}

CsvTable parse_csv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return parse_stream(in, source);
}

}  // namespace cvarl
