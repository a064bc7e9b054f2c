#include "cvarl/core/csv.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"

namespace cvarl {
namespace {

void expect_error(const std::string& text, const std::string& message) {
  try {
    parse_csv(text, "d.csv");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(Csv, ParsesHeaderAndNumbersByColumn) {
  const CsvTable t = parse_csv("a, b ,c\r\n1,2.5,-3e-2\n+4, 5 ,6\n\n", "d.csv");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.data[2][0], -3e-2);
  EXPECT_EQ(t.data[0][1], 4.0);
  EXPECT_EQ(t.data[1][1], 5.0);
  EXPECT_EQ(t.column("c"), 2);
  EXPECT_EQ(t.source, "d.csv");
}

TEST(Csv, EveryKindOfBadInputNamesFileAndLine) {
  expect_error("", "d.csv: empty file, expected a header row");
  expect_error("a,b\n", "d.csv: no data rows after the header");
  expect_error("a,b\n1,nan\n", "d.csv:2: column 'b': non-finite value 'nan'");
  expect_error("a,b\n1,2\ninf,2\n", "d.csv:3: column 'a': non-finite value 'inf'");
  expect_error("a,b\n1,x2\n", "d.csv:2: column 'b': 'x2' is not a number");
  expect_error("a,b\n1,2 3\n", "d.csv:2: column 'b': '2 3' is not a number");
  expect_error("a,b\n1,2\n3\n", "d.csv:3: expected 2 fields, found 1");
  expect_error("a,b\n1,2,3\n", "d.csv:2: expected 2 fields, found 3");
  expect_error("a,b\n1,\n", "d.csv:2: empty value in column 'b'");
  expect_error("a,a\n1,2\n", "d.csv:1: duplicate column name 'a'");
  expect_error("a,b\n1,2\n\n3,4\n", "d.csv:3: blank line between data rows");
  expect_error("a,b\n1,1e999\n",
               "d.csv:2: column 'b': value '1e999' is out of the range of a double");
}

TEST(Csv, MissingColumnAndMissingFile) {
  const CsvTable t = parse_csv("a,b\n1,2\n", "d.csv");
  try {
    t.column("zz");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "d.csv: no column named 'zz' (columns: a,b)");
  }
  EXPECT_THROW(read_csv("/nonexistent/cvarl.csv"), InputError);
  const auto path = std::filesystem::temp_directory_path() / "cvarl_csv_test.csv";
  write_file_atomic(path, "u,y\n1,2\n3,4\n");
  EXPECT_EQ(read_csv(path).data[1][1], 4.0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cvarl
