// libFuzzer target: the strict numeric CSV reader (core/csv.h).
#include <cmath>
#include <set>

#include "cvarl/core/csv.h"
#include "cvarl/core/printable.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using cvarl::fuzz::check;
  const std::string source = "fuzz.csv";
  return cvarl::fuzz::run(source, [&] {
    const cvarl::CsvTable t = cvarl::parse_csv(cvarl::fuzz::text(data, size), source);
    check(!t.columns.empty() && t.rows() > 0, "a table has columns and rows");
    check(t.data.size() == t.columns.size(), "one data vector per column");
    std::set<std::string> names;
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      check(!t.columns[c].empty() && cvarl::valid_utf8(t.columns[c]), "names are UTF-8 text");
      check(names.insert(t.columns[c]).second, "names are unique");
      check(t.data[c].size() == t.rows(), "columns have equal length");
      for (double v : t.data[c]) check(std::isfinite(v), "values are finite");
      check(t.column(t.columns[c]) == static_cast<int>(c), "column() finds every name");
    }
  });
}
