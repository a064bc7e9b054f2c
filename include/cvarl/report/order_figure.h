// Order selection: AIC (or log|R|) against the state order n for every
// observer-target pair of one phase, a line per history length l, the chosen
// (l, n) ringed. Read it as the paper's trade-off: log|R| falls as n grows,
// AIC adds the price of parameters, and its minimum picks n.
#pragma once

#include <string>
#include <vector>

#include "cvarl/report/canvas.h"
#include "cvarl/report/run_data.h"

namespace cvarl::report {

enum class OrderQuantity { kAic, kLogDetR };

// Small multiples, one per Table 1 row of `phase` that has candidates.
// Empty figure (width 0) when there are none.
Figure order_selection_figure(const std::vector<Table1Entry>& table1, const std::string& phase,
                              OrderQuantity quantity);

}  // namespace cvarl::report
