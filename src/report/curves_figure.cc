#include "cvarl/report/curves_figure.h"

#include <algorithm>
#include <map>

#include "report/figure_grid.h"

namespace cvarl::report {

namespace {

constexpr int kTitleH = 56;

// One legend for all panels, in the title band (colours mean the same in
// every panel).
void draw_shared_legend(cairo_t* cr, const std::vector<LegendEntry>& entries) {
  double x = 12;
  for (const auto& e : entries) {
    set_colour(cr, e.colour);
    cairo_set_line_width(cr, 2.2);
    if (e.dashed) {
      const double d[] = {4, 2};
      cairo_set_dash(cr, d, 2, 0);
    }
    cairo_move_to(cr, x, 42);
    cairo_line_to(cr, x + 20, 42);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, x + 25, 46, e.label, 11);
    x += 40 + 7.0 * static_cast<double>(e.label.size());
  }
}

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
  const internal::Grid grid =
      internal::make_grid(static_cast<int>(panels.size()), 2, 400, 250, kTitleH);
  Figure f{grid.width, grid.height, nullptr};
  f.draw = [curves, panels, grid](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, grid.width / 2.0, 24, "Success rate per window of trials", 15,
              Align::kCentre, true);
    std::vector<LegendEntry> legend;
    for (std::size_t m = 0; m < kRateMetrics.size(); ++m) {
      legend.push_back({metric_label(kRateMetrics[m]), palette(static_cast<int>(m)),
                        kRateMetrics[m] == "collision"});
    }
    draw_shared_legend(cr, legend);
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
      for (std::size_t m = 0; m < kRateMetrics.size(); ++m) {
        for (const auto& c : curves) {
          if (c.method != method || c.stage != stage || c.metric != kRateMetrics[m]) continue;
          const bool dashed = c.metric == "collision";
          draw_series(cr, ax, c.trial_end, c.value, palette(static_cast<int>(m)), 2.0, dashed);
        }
      }
    }
  };
  return f;
}

Figure learning_steps_figure(const std::vector<CurveSeries>& curves) {
  const auto panels = panels_of(curves, false);
  if (panels.empty()) return {};
  const internal::Grid grid =
      internal::make_grid(static_cast<int>(panels.size()), 2, 400, 250, kTitleH);
  Figure f{grid.width, grid.height, nullptr};
  const double x_all = max_trial(curves);
  f.draw = [curves, panels, grid, x_all](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, grid.width / 2.0, 24, "Average steps per trial", 15,
              Align::kCentre, true);
    // Stages in order of first appearance, one colour each across panels.
    std::vector<std::string> stages;
    for (const auto& c : curves) {
      if (c.metric == "avg_steps" &&
          std::find(stages.begin(), stages.end(), c.stage) == stages.end()) {
        stages.push_back(c.stage);
      }
    }
    std::vector<LegendEntry> legend;
    for (std::size_t k = 0; k < stages.size(); ++k) {
      legend.push_back({stages[k], palette(static_cast<int>(k))});
    }
    draw_shared_legend(cr, legend);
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
      for (const auto& c : curves) {
        if (c.method != method || c.metric != "avg_steps") continue;
        const auto k = std::find(stages.begin(), stages.end(), c.stage) - stages.begin();
        draw_series(cr, ax, c.trial_end, c.value, palette(static_cast<int>(k)), 2.0);
      }
    }
  };
  return f;
}

}  // namespace cvarl::report
