// Text from input files in error messages (core/printable.h), and the CSV
// reader's use of it: a message stays one printable line whatever the file
// holds, and column names must be UTF-8 text.
#include "cvarl/core/printable.h"

#include <gtest/gtest.h>

#include <string>

#include "cvarl/core/csv.h"
#include "cvarl/core/error.h"

namespace cvarl {
namespace {

TEST(Printable, EscapesEveryByteOutsidePrintableAscii) {
  EXPECT_EQ(printable("a b~"), "a b~");
  EXPECT_EQ(printable(std::string("x\ny\r\t\0z", 7)), "x\\x0ay\\x0d\\x09\\x00z");
  EXPECT_EQ(printable("caf\xc3\xa9"), "caf\\xc3\\xa9");
  EXPECT_EQ(printable("\xff"), "\\xff");
}

TEST(Printable, CutsLongTextWithAnEllipsis) {
  EXPECT_EQ(printable(std::string(100, 'a'), 5), "aaaaa...");
  EXPECT_EQ(printable("abc", 3), "abc");
}

TEST(Utf8, AcceptsWellFormedTextAndRejectsTheRest) {
  EXPECT_TRUE(valid_utf8(""));
  EXPECT_TRUE(valid_utf8("plain"));
  EXPECT_TRUE(valid_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x99\x82"));  // e-acute, euro, emoji
  EXPECT_FALSE(valid_utf8("\xff"));
  EXPECT_FALSE(valid_utf8("\x80"));              // continuation without a lead
  EXPECT_FALSE(valid_utf8("\xc3"));              // truncated sequence
  EXPECT_FALSE(valid_utf8("\xc3\x28"));          // bad continuation
  EXPECT_FALSE(valid_utf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(valid_utf8("\xed\xa0\x80"));      // a UTF-16 surrogate
  EXPECT_FALSE(valid_utf8("\xf4\x90\x80\x80"));  // above U+10FFFF
}

std::string csv_error(const std::string& text) {
  try {
    parse_csv(text, "d.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvText, ABadFieldIsQuotedPrintably) {
  EXPECT_EQ(csv_error("a,b\n1,\xc3\x28\n"), "d.csv:2: column 'b': '\\xc3(' is not a number");
  EXPECT_EQ(csv_error(std::string("a,b\n1,2\x01\n", 9)),
            "d.csv:2: column 'b': '2\\x01' is not a number");
}

// A column name (valid UTF-8 may still hold
// a carriage return or another control byte) and a name asked for (a flag,
// a model's channel) were quoted raw.
TEST(CsvText, ColumnNamesAreQuotedPrintably) {
  EXPECT_EQ(csv_error("a,b\rc\n1,x\n"), "d.csv:2: column 'b\\x0dc': 'x' is not a number");
  EXPECT_EQ(csv_error("a,b\x01\n1,inf\n"), "d.csv:2: column 'b\\x01': non-finite value 'inf'");
  const CsvTable t = parse_csv("a,b\x7f\n1,2\n", "d.csv");
  try {
    t.column("u\nv");
    FAIL() << "found a column that is not there";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "d.csv: no column named 'u\\x0av' (columns: a,b\\x7f)");
  }
}

TEST(CsvText, AColumnNameMustBeUtf8) {
  EXPECT_EQ(csv_error("a,b\xff\n1,2\n"), "d.csv:1: column name 'b\\xff' is not valid UTF-8");
  EXPECT_EQ(csv_error("a,caf\xc3\xa9\n1,2\n"), "");
}

}  // namespace
}  // namespace cvarl
