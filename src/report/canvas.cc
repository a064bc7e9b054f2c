#include "cvarl/report/canvas.h"

#include <cairo-svg.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"

namespace cvarl::report {

namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// cairo numbers SVG surfaces and images by process-wide counters; renumber
// them by first appearance so the same drawing always gives the same text.
std::string normalise_svg_ids(const std::string& svg) {
  std::string out;
  out.reserve(svg.size());
  std::map<std::string, std::string> renamed;
  std::map<std::string, int> next;
  std::size_t i = 0;
  while (i < svg.size()) {
    bool matched = false;
    for (const char* lead : {"id=\"", "#"}) {
      const std::size_t ll = std::strlen(lead);
      if (svg.compare(i, ll, lead) != 0) continue;
      for (const char* prefix : {"surface", "image"}) {
        const std::size_t pl = std::strlen(prefix);
        std::size_t j = i + ll + pl;
        if (svg.compare(i + ll, pl, prefix) != 0 || j >= svg.size() ||
            !std::isdigit(static_cast<unsigned char>(svg[j]))) {
          continue;
        }
        while (j < svg.size() && std::isdigit(static_cast<unsigned char>(svg[j]))) ++j;
        const std::string old = svg.substr(i + ll, j - i - ll);
        auto it = renamed.find(old);
        if (it == renamed.end())
          it = renamed.emplace(old, prefix + std::to_string(++next[prefix])).first;
        out.append(lead);
        out += it->second;
        i = j;
        matched = true;
        break;
      }
      if (matched) break;
    }
    if (!matched) out += svg[i++];
  }
  return out;
}

void check(cairo_status_t s, const char* what) {
  if (s != CAIRO_STATUS_SUCCESS) {
    throw RunError(fmt::format("cairo: {}: {}", what, cairo_status_to_string(s)));
  }
}

}  // namespace

std::string render_png(int width, int height, const DrawFn& draw) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  check(cairo_surface_status(s), "image surface");
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr);
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  std::string bytes;
  if (st == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    st = cairo_surface_write_to_png_stream(s, append_bytes, &bytes);
  }
  cairo_surface_destroy(s);
  check(st, "drawing a PNG");
  return bytes;
}

std::string render_svg(int width, int height, const DrawFn& draw) {
  std::string text;
  cairo_surface_t* s = cairo_svg_surface_create_for_stream(append_bytes, &text, width, height);
  check(cairo_surface_status(s), "SVG surface");
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr);
  cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  check(st, "drawing an SVG");
  return normalise_svg_ids(text);
}

void write_figure(const std::filesystem::path& stem, const Figure& figure) {
  auto png = stem;
  png += ".png";
  auto svg = stem;
  svg += ".svg";
  write_file_atomic(png, render_png(figure.width, figure.height, figure.draw));
  write_file_atomic(svg, render_svg(figure.width, figure.height, figure.draw));
}

Rgb palette(int i) {
  // Okabe-Ito, without the yellow that vanishes on white.
  static const Rgb kColours[] = {{0.00, 0.45, 0.70}, {0.84, 0.37, 0.00}, {0.00, 0.62, 0.45},
                                 {0.80, 0.47, 0.65}, {0.34, 0.71, 0.91}, {0.90, 0.62, 0.00},
                                 {0.35, 0.35, 0.35}};
  constexpr int kCount = sizeof(kColours) / sizeof(kColours[0]);
  return kColours[((i % kCount) + kCount) % kCount];
}

void set_colour(cairo_t* cr, const Rgb& c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void draw_text(cairo_t* cr, double x, double y, const std::string& text, double size, Align align,
               bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  double dx = align == Align::kLeft     ? 0
              : align == Align::kCentre ? -ext.x_advance / 2
                                        : -ext.x_advance;
  cairo_move_to(cr, x + dx, y);
  cairo_show_text(cr, text.c_str());
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string tick_label(double v, double step) {
  int decimals = 0;
  while (decimals < 6 && std::fabs(step * std::pow(10.0, decimals) -
                                   std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.size() > 1 && s[0] == '-' && std::stod(s) == 0.0) s.erase(0, 1);
  return s;
}

double Axes::px(double x) const { return left + (x - x_min) / (x_max - x_min) * width; }
double Axes::py(double y) const { return top + height - (y - y_min) / (y_max - y_min) * height; }

void nice_range(double& lo, double& hi, int target_ticks) {
  if (!(hi > lo)) {
    const double pad = std::max(1.0, std::fabs(lo) * 0.1);
    lo -= pad;
    hi += pad;
  }
  auto t = nice_ticks(lo, hi, target_ticks);
  if (t.size() >= 2) {
    const double step = t[1] - t[0];
    lo = std::min(lo, t.front() > lo ? t.front() - step : t.front());
    hi = std::max(hi, t.back() < hi ? t.back() + step : t.back());
  }
}

void draw_axes(cairo_t* cr, const Axes& ax, const std::string& title, const std::string& x_label,
               const std::string& y_label) {
  cairo_save(cr);
  cairo_set_line_width(cr, 1);
  // Grid and ticks.
  const auto xt = nice_ticks(ax.x_min, ax.x_max, 5);
  const auto yt = nice_ticks(ax.y_min, ax.y_max, 5);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1;
  const double ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  // Large numbers in thousands or millions, so labels stay short.
  auto unit_of = [](const std::vector<double>& t, double& unit, const char*& suffix) {
    double m = 0;
    for (double v : t) m = std::max(m, std::fabs(v));
    unit = m >= 1e6 ? 1e6 : m >= 1e4 ? 1e3 : 1;
    suffix = m >= 1e6 ? "M" : m >= 1e4 ? "k" : "";
  };
  double xu = 1, yu = 1;
  const char* xsuf = "";
  const char* ysuf = "";
  unit_of(xt, xu, xsuf);
  unit_of(yt, yu, ysuf);
  for (double v : xt) {
    const double x = std::round(ax.px(v)) + 0.5;
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
    cairo_move_to(cr, x, ax.top);
    cairo_line_to(cr, x, ax.top + ax.height);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    draw_text(cr, x, ax.top + ax.height + 13, tick_label(v / xu, xs / xu).append(xsuf), 10,
              Align::kCentre);
  }
  for (double v : yt) {
    const double y = std::round(ax.py(v)) + 0.5;
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
    cairo_move_to(cr, ax.left, y);
    cairo_line_to(cr, ax.left + ax.width, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    draw_text(cr, ax.left - 4, y + 3.5, tick_label(v / yu, ys / yu).append(ysuf), 10,
              Align::kRight);
  }
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_rectangle(cr, std::round(ax.left) + 0.5, std::round(ax.top) + 0.5, std::round(ax.width),
                  std::round(ax.height));
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  if (!title.empty())
    draw_text(cr, ax.left + ax.width / 2, ax.top - 7, title, 12, Align::kCentre, true);
  if (!x_label.empty()) {
    draw_text(cr, ax.left + ax.width / 2, ax.top + ax.height + 28, x_label, 11, Align::kCentre);
  }
  if (!y_label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, ax.left - 36, ax.top + ax.height / 2);
    cairo_rotate(cr, -M_PI / 2);
    draw_text(cr, 0, 0, y_label, 11, Align::kCentre);
    cairo_restore(cr);
  }
  cairo_restore(cr);
}

void draw_series(cairo_t* cr, const Axes& ax, const std::vector<double>& xs,
                 const std::vector<double>& ys, const Rgb& colour, double line_width, bool dashed) {
  const std::size_t n = std::min(xs.size(), ys.size());
  if (n == 0) return;
  cairo_save(cr);
  cairo_rectangle(cr, ax.left, ax.top, ax.width, ax.height);
  cairo_clip(cr);
  set_colour(cr, colour);
  cairo_set_line_width(cr, line_width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (dashed) {
    const double d[] = {5, 3};
    cairo_set_dash(cr, d, 2, 0);
  }
  cairo_move_to(cr, ax.px(xs[0]), ax.py(ys[0]));
  for (std::size_t i = 1; i < n; ++i) cairo_line_to(cr, ax.px(xs[i]), ax.py(ys[i]));
  if (n == 1) cairo_rel_line_to(cr, 0.01, 0);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_marker(cairo_t* cr, double x, double y, Marker m, double size, const Rgb& colour) {
  cairo_save(cr);
  set_colour(cr, colour);
  cairo_set_line_width(cr, 1.8);
  const double r = size / 2;
  switch (m) {
    case Marker::kCircle:
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      cairo_fill(cr);
      break;
    case Marker::kRing:
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      cairo_stroke(cr);
      break;
    case Marker::kSquare:
      cairo_rectangle(cr, x - r, y - r, size, size);
      cairo_fill(cr);
      break;
    case Marker::kTriangle:
      cairo_move_to(cr, x, y - r * 1.15);
      cairo_line_to(cr, x + r, y + r * 0.75);
      cairo_line_to(cr, x - r, y + r * 0.75);
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
    case Marker::kCross:
      cairo_set_line_width(cr, 2.5);
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      cairo_stroke(cr);
      break;
    case Marker::kStar:
      for (int k = 0; k < 10; ++k) {
        const double a = -M_PI / 2 + k * M_PI / 5;
        const double rr = k % 2 == 0 ? r * 1.25 : r * 0.5;
        if (k == 0)
          cairo_move_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        else
          cairo_line_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
      }
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
  }
  cairo_restore(cr);
}

void draw_legend(cairo_t* cr, double x, double y, const std::vector<LegendEntry>& entries,
                 double font_size) {
  if (entries.empty()) return;
  cairo_save(cr);
  const double line_h = font_size + 5;
  double wmax = 0;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font_size);
  for (const auto& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.label.c_str(), &ext);
    wmax = std::max(wmax, ext.x_advance);
  }
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, x, y, wmax + 36, line_h * static_cast<double>(entries.size()) + 6);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double cy = y + 3 + line_h * (static_cast<double>(i) + 0.5);
    if (e.is_marker) {
      draw_marker(cr, x + 14, cy, e.marker, 8, e.colour);
    } else {
      set_colour(cr, e.colour);
      cairo_set_line_width(cr, 2.2);
      if (e.dashed) {
        const double d[] = {4, 2};
        cairo_set_dash(cr, d, 2, 0);
      }
      cairo_move_to(cr, x + 5, cy);
      cairo_line_to(cr, x + 23, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, x + 29, cy + font_size * 0.35, e.label, font_size);
  }
  cairo_restore(cr);
}

}  // namespace cvarl::report
