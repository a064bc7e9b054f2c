// Tables 1 and 2 in the paper's layout with the paper's numbers beside
// cvarl's, as neutral tables rendered to Markdown (table1.md, table2.md) or
// HTML (report.html).
#pragma once

#include <string>
#include <vector>

#include "cvarl/report/run_data.h"

namespace cvarl::report {

// A titled table of text cells; `note` is a paragraph shown above it.
struct TextTable {
  std::string title;
  std::string note;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// A document: a heading, an intro paragraph and tables.
struct TableDoc {
  std::string heading;
  std::string intro;
  std::vector<TextTable> tables;
};

// Table 1: one table per phase (computer simulation, real experiments); each
// row is an observer-target pair with cvarl's l, n, log|R|, AIC and the
// paper's. Pairs only one side has show "-" on the other.
TableDoc table1_doc(const Results& r);

// Table 2 (before / after re-learning in the real world, cvarl beside the
// paper), then the simulation evaluation, the baselines and the model swap.
TableDoc table2_doc(const Results& r);

std::string to_markdown(const TableDoc& doc);
// The tables as HTML fragments (h2, p, table), escaped.
std::string to_html(const TableDoc& doc);

// "57/100".
std::string fraction(int k, int n);

}  // namespace cvarl::report
