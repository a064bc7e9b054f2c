// Learning curves from curves.csv: one panel per method and learning stage
// (e.g. "cva: passer", "cva: shooter", "real: relearn_shooter"), the success
// rates per window of trials against the trials done.
#pragma once

#include <vector>

#include "cvarl/report/canvas.h"
#include "cvarl/report/run_data.h"

namespace cvarl::report {

// Rates (pass_success, shoot_success, collision) in [0, 1] per window.
// Empty figure (width 0) when there are no rate curves.
Figure learning_curves_figure(const std::vector<CurveSeries>& curves);

// Average steps per trial per window, one panel per method, a line per stage.
// Empty figure (width 0) when there are no avg_steps curves.
Figure learning_steps_figure(const std::vector<CurveSeries>& curves);

}  // namespace cvarl::report
