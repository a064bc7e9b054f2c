#include "cvarl/report/paper.h"

namespace cvarl::report {

const std::vector<PaperTable1Row>& paper_table1() {
  static const std::vector<PaperTable1Row> rows = {
      {"simulation", "shooter", "ball", 2, 4, 0.23, 138},
      {"simulation", "shooter", "goal", 1, 2, -0.01, 121},
      {"simulation", "shooter", "passer", 3, 6, 1.22, 210},
      {"simulation", "passer", "ball", 2, 4, 0.78, 142},
      {"simulation", "passer", "shooter", 3, 5, 0.85, 198},
      {"real", "shooter", "ball", 4, 4, 1.88, 284},
      {"real", "shooter", "goal", 1, 3, -1.73, -817},
      {"real", "shooter", "passer", 5, 4, 3.43, 329},
      {"real", "passer", "ball", 4, 4, 1.36, 173},
      {"real", "passer", "shooter", 5, 4, 2.17, 284},
  };
  return rows;
}

namespace {
Metrics paper_table2(int trials, int shots, int passes, int collisions, double steps) {
  Metrics m;
  m.trials = trials;
  m.shoot_success = shots;
  m.pass_success = passes;
  m.collisions = collisions;
  m.avg_steps = steps;
  return m;
}
}  // namespace

Metrics paper_table2_before() { return paper_table2(100, 57, 30, 25, 563); }
Metrics paper_table2_after() { return paper_table2(50, 32, 22, 6, 483); }

}  // namespace cvarl::report
