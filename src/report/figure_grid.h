// The grid of small multiples most figures use: panels of one size in rows
// of `columns`, under a title band.
#pragma once

#include <algorithm>

#include "cvarl/report/canvas.h"

namespace cvarl::report::internal {

struct Grid {
  int columns = 1, rows = 1;
  int cell_w = 0, cell_h = 0, title_h = 0;
  int width = 0, height = 0;
  // Plot box of panel `i`, leaving room for tick labels and titles.
  Axes axes(int i) const {
    Axes a;
    const int c = i % columns, r = i / columns;
    a.left = c * cell_w + 62;
    a.top = title_h + r * cell_h + 28;
    a.width = cell_w - 62 - 18;
    a.height = cell_h - 28 - 42;
    return a;
  }
};

inline Grid make_grid(int panels, int max_columns, int cell_w, int cell_h, int title_h) {
  Grid g;
  g.columns = std::max(1, std::min(max_columns, panels));
  g.rows = std::max(1, (panels + g.columns - 1) / g.columns);
  g.cell_w = cell_w;
  g.cell_h = cell_h;
  g.title_h = title_h;
  g.width = g.columns * cell_w;
  g.height = title_h + g.rows * cell_h;
  return g;
}

}  // namespace cvarl::report::internal
