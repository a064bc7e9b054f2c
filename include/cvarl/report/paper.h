// The paper's published numbers (Tables 1 and 2), the reference column of
// every table cvarl writes.
#pragma once

#include <string>
#include <vector>

#include "cvarl/report/run_data.h"

namespace cvarl::report {

struct PaperTable1Row {
  std::string phase;  // "simulation" or "real"
  std::string observer, target;
  int l, n;
  double log_det_R, aic;
};

// Table 1 of the paper, in its row order.
const std::vector<PaperTable1Row>& paper_table1();

// Table 2 of the paper: 100 trials before re-learning, 50 after. Only
// trials, shoot_success, pass_success, collisions and avg_steps are the
// paper's; it counts nothing else (the other members are 0 or empty).
Metrics paper_table2_before();
Metrics paper_table2_after();

}  // namespace cvarl::report
