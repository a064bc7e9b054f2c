// Cairo drawing shared by every figure: render one drawing function to PNG
// bytes, SVG text or both files, and a small plotting kit (axes with nice
// ticks, lines, markers, text, a colour palette).
#pragma once

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace cvarl::report {

struct Rgb {
  double r = 0, g = 0, b = 0;
};

// Draws a whole picture of the size the surface was made with.
using DrawFn = std::function<void(cairo_t*)>;

// A figure ready to render: its size and how to draw it.
struct Figure {
  int width = 0, height = 0;
  DrawFn draw;
};

// PNG (RGB24, white where nothing is drawn) bytes of `draw` on a w x h image.
std::string render_png(int width, int height, const DrawFn& draw);
// SVG text of `draw` on a w x h page.
std::string render_svg(int width, int height, const DrawFn& draw);
// Writes `stem`.png and `stem`.svg atomically.
void write_figure(const std::filesystem::path& stem, const Figure& figure);

// A qualitative palette (colour-blind friendly), cycling.
Rgb palette(int i);
void set_colour(cairo_t* cr, const Rgb& c, double alpha = 1.0);

enum class Align { kLeft, kCentre, kRight };
// Draws `text` with its baseline at y (DejaVu Sans, `size` px).
void draw_text(cairo_t* cr, double x, double y, const std::string& text, double size,
               Align align = Align::kLeft, bool bold = false);

// Round tick positions covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target);
// A tick label without needless digits ("0.5", "100", "-817").
std::string tick_label(double v, double step);

// A plotting area: the box (in pixels) and the data ranges it shows.
struct Axes {
  double left = 0, top = 0, width = 0, height = 0;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  double px(double x) const;
  double py(double y) const;
};

// Widens [lo, hi] to nice tick bounds (and by a margin when lo == hi).
void nice_range(double& lo, double& hi, int target_ticks);

// Frame, grid, ticks and labels of `ax`; `title` above it.
void draw_axes(cairo_t* cr, const Axes& ax, const std::string& title, const std::string& x_label,
               const std::string& y_label);

// A polyline through the points inside the axes (clipped to the box).
void draw_series(cairo_t* cr, const Axes& ax, const std::vector<double>& xs,
                 const std::vector<double>& ys, const Rgb& colour, double line_width,
                 bool dashed = false);

enum class Marker { kCircle, kSquare, kTriangle, kCross, kStar, kRing };
void draw_marker(cairo_t* cr, double x, double y, Marker m, double size, const Rgb& colour);

// A legend box at (x, y) (top left), one line per entry.
struct LegendEntry {
  std::string label;
  Rgb colour;
  bool dashed = false;
  bool is_marker = false;
  Marker marker = Marker::kCircle;
};
void draw_legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries,
                 double font_size = 11);

}  // namespace cvarl::report
