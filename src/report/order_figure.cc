#include "cvarl/report/order_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "report/figure_grid.h"

namespace cvarl::report {

Figure order_selection_figure(const std::vector<Table1Entry>& table1, const std::string& phase,
                              OrderQuantity quantity) {
  std::vector<Table1Entry> rows;
  std::set<int> lags;
  for (const auto& e : table1) {
    if (e.phase != phase || e.candidates.empty()) continue;
    rows.push_back(e);
    for (const auto& c : e.candidates) lags.insert(c.l);
  }
  if (rows.empty()) return {};
  const bool aic = quantity == OrderQuantity::kAic;
  const internal::Grid grid = internal::make_grid(static_cast<int>(rows.size()), 3, 320, 240, 58);
  const std::vector<int> lag_list(lags.begin(), lags.end());
  auto value = [aic](const OrderCandidate& c) { return aic ? c.aic : c.log_det_R; };
  Figure f{grid.width, grid.height, nullptr};
  f.draw = [=](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    const std::string what = aic ? "AIC" : "log|R|";
    draw_text(cr, grid.width / 2.0, 22,
              fmt::format("{} against the state order n ({}), chosen (l, n) ringed", what,
                          phase == "real" ? "real experiments" : "computer simulation"),
              14, Align::kCentre, true);
    // One shared legend of the history lengths, across the title band.
    double lx = 12;
    for (std::size_t i = 0; i < lag_list.size(); ++i) {
      set_colour(cr, palette(static_cast<int>(i)));
      cairo_set_line_width(cr, 2);
      cairo_move_to(cr, lx, 42);
      cairo_line_to(cr, lx + 18, 42);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      draw_text(cr, lx + 22, 46, fmt::format("l = {}", lag_list[i]), 11);
      lx += 72;
    }
    for (std::size_t p = 0; p < rows.size(); ++p) {
      const Table1Entry& e = rows[p];
      Axes ax = grid.axes(static_cast<int>(p));
      ax.x_min = 1e300;
      ax.x_max = -1e300;
      ax.y_min = 1e300;
      ax.y_max = -1e300;
      for (const auto& c : e.candidates) {
        ax.x_min = std::min(ax.x_min, static_cast<double>(c.n));
        ax.x_max = std::max(ax.x_max, static_cast<double>(c.n));
        ax.y_min = std::min(ax.y_min, value(c));
        ax.y_max = std::max(ax.y_max, value(c));
      }
      const double chosen_v = aic ? e.aic : e.log_det_R;
      ax.y_min = std::min(ax.y_min, chosen_v);
      ax.y_max = std::max(ax.y_max, chosen_v);
      if (ax.x_max == ax.x_min) {
        ax.x_min -= 1;
        ax.x_max += 1;
      } else {
        ax.x_min -= 0.3;
        ax.x_max += 0.3;
      }
      nice_range(ax.y_min, ax.y_max, 4);
      draw_axes(cr, ax, e.observer + " -> " + e.target, "state order n", what);
      for (std::size_t i = 0; i < lag_list.size(); ++i) {
        std::vector<std::pair<int, double>> pts;
        for (const auto& c : e.candidates) {
          if (c.l == lag_list[i]) pts.emplace_back(c.n, value(c));
        }
        std::sort(pts.begin(), pts.end());
        std::vector<double> xs, ys;
        for (const auto& [n, v] : pts) {
          xs.push_back(n);
          ys.push_back(v);
        }
        const bool chosen_l = lag_list[i] == e.l;
        draw_series(cr, ax, xs, ys, palette(static_cast<int>(i)), chosen_l ? 2.6 : 1.2);
        for (std::size_t k = 0; k < xs.size(); ++k) {
          draw_marker(cr, ax.px(xs[k]), ax.py(ys[k]), Marker::kCircle, chosen_l ? 5 : 3.5,
                      palette(static_cast<int>(i)));
        }
      }
      const double cx = ax.px(e.n), cy = ax.py(chosen_v);
      draw_marker(cr, cx, cy, Marker::kRing, 14, {0.85, 0.1, 0.1});
      cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
      const bool right_half = cx > ax.left + ax.width / 2;
      draw_text(cr, cx + (right_half ? -10 : 10), cy - 9, fmt::format("l={} n={}", e.l, e.n), 10,
                right_half ? Align::kRight : Align::kLeft, true);
    }
  };
  return f;
}

}  // namespace cvarl::report
