#include "cvarl/report/curves_figure.h"

#include <algorithm>
#include <map>

#include "report/figure_grid.h"

namespace cvarl::report {

namespace {

const std::vector<std::string> kRateMetrics = {"pass_success", "shoot_success", "collision"};

std::string metric_label(const std::string& m) {
  if (m == "pass_success") return "passes";
  if (m == "shoot_success") return "goals";
  if (m == "collision") return "collisions";
  return m;
}

// (method, stage) panels in file order.
std::vector<std::pair<std::string, std::string>> panels_of(const std::vector<CurveSeries>& curves,
                                                           bool rates) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& c : curves) {
    const bool is_rate =
        std::find(kRateMetrics.begin(), kRateMetrics.end(), c.metric) != kRateMetrics.end();
    if (rates != is_rate || c.value.empty()) continue;
    auto key = rates ? std::make_pair(c.method, c.stage) : std::make_pair(c.method, std::string());
    if (std::find(out.begin(), out.end(), key) == out.end()) out.push_back(key);
  }
  return out;
}

double max_trial(const std::vector<CurveSeries>& curves) {
  double m = 1;
  for (const auto& c : curves) {
    for (double t : c.trial_end) m = std::max(m, t);
  }
  return m;
}

}  // namespace

Figure learning_curves_figure(const std::vector<CurveSeries>& curves) {
  const auto panels = panels_of(curves, true);
  if (panels.empty()) return {};
  const internal::Grid grid = internal::make_grid(static_cast<int>(panels.size()), 2, 400, 250, 40);
  Figure f{grid.width, grid.height, nullptr};
  f.draw = [curves, panels, grid](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, grid.width / 2.0, 24, "Learning curves: success rate per window of trials", 15,
              Align::kCentre, true);
    for (std::size_t p = 0; p < panels.size(); ++p) {
      const auto& [method, stage] = panels[p];
      double x_max = 1;
      for (const auto& c : curves) {
        if (c.method == method && c.stage == stage) {
          for (double t : c.trial_end) x_max = std::max(x_max, t);
        }
      }
      Axes ax = grid.axes(static_cast<int>(p));
      ax.x_min = 0;
      ax.x_max = x_max;
      nice_range(ax.x_min, ax.x_max, 5);
      ax.y_min = 0;
      ax.y_max = 1;
      draw_axes(cr, ax, method + ": " + stage, "trials", "rate per window");
      std::vector<LegendEntry> legend;
      for (std::size_t m = 0; m < kRateMetrics.size(); ++m) {
        for (const auto& c : curves) {
          if (c.method != method || c.stage != stage || c.metric != kRateMetrics[m]) continue;
          const bool dashed = c.metric == "collision";
          draw_series(cr, ax, c.trial_end, c.value, palette(static_cast<int>(m)), 2.0, dashed);
          legend.push_back({metric_label(c.metric), palette(static_cast<int>(m)), dashed});
        }
      }
      draw_legend(cr, ax.left + 8, ax.top + 6, legend, 10);
    }
  };
  return f;
}

Figure learning_steps_figure(const std::vector<CurveSeries>& curves) {
  const auto panels = panels_of(curves, false);
  if (panels.empty()) return {};
  const internal::Grid grid = internal::make_grid(static_cast<int>(panels.size()), 2, 400, 250, 40);
  Figure f{grid.width, grid.height, nullptr};
  const double x_all = max_trial(curves);
  f.draw = [curves, panels, grid, x_all](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, grid.width / 2.0, 24, "Learning curves: average steps per trial", 15,
              Align::kCentre, true);
    for (std::size_t p = 0; p < panels.size(); ++p) {
      const std::string& method = panels[p].first;
      Axes ax = grid.axes(static_cast<int>(p));
      ax.x_min = 0;
      ax.x_max = x_all;
      ax.y_min = 0;
      ax.y_max = 1;
      for (const auto& c : curves) {
        if (c.method != method || c.metric != "avg_steps") continue;
        for (double v : c.value) ax.y_max = std::max(ax.y_max, v);
      }
      nice_range(ax.x_min, ax.x_max, 5);
      nice_range(ax.y_min, ax.y_max, 5);
      draw_axes(cr, ax, method, "trials", "steps per trial");
      std::vector<LegendEntry> legend;
      int k = 0;
      for (const auto& c : curves) {
        if (c.method != method || c.metric != "avg_steps") continue;
        draw_series(cr, ax, c.trial_end, c.value, palette(k), 2.0);
        legend.push_back({c.stage, palette(k)});
        ++k;
      }
      draw_legend(cr, ax.left + 8, ax.top + 6, legend, 10);
    }
  };
  return f;
}

}  // namespace cvarl::report
