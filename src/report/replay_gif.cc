#include "cvarl/report/replay_gif.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include "cvarl/core/error.h"
#include "cvarl/report/camera_strip.h"
#include "cvarl/report/gif.h"
#include "cvarl/report/topview.h"

namespace cvarl::report {

namespace {

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

SurfacePtr make_surface(int w, int h) {
  SurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), &cairo_surface_destroy);
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw RunError("cairo: cannot make a GIF frame");
  return s;
}

template <typename F>
void paint(cairo_surface_t* s, F&& draw) {
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr);
  cairo_destroy(cr);
  cairo_surface_flush(s);
}

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

// The top view's own colours, then their blends with the field (where
// antialiased edges land), up to `colours`.
std::vector<Rgb8> topview_palette(int colours) {
  const std::vector<Rgb> base = topview_colours();
  std::vector<Rgb8> out;
  for (const auto& c : base) out.push_back(to_rgb8(c));
  const Rgb field = base[2], white{1, 1, 1};
  for (std::size_t i = 0; i < base.size() && static_cast<int>(out.size()) < colours; ++i) {
    if (i != 2) out.push_back(to_rgb8(mix(base[i], field, 0.5)));
  }
  for (std::size_t i = 1; i < base.size() && static_cast<int>(out.size()) < colours; ++i) {
    out.push_back(to_rgb8(mix(base[i], white, 0.5)));
  }
  out.resize(
      std::min<std::size_t>(out.size(), static_cast<std::size_t>(std::clamp(colours, 2, 256))));
  return out;
}

std::string events_text(const ReplayStep& s) {
  std::string out;
  for (const auto& e : s.events) out += (out.empty() ? "" : " ") + e;
  return out;
}

}  // namespace

std::size_t topview_gif_frames(std::size_t steps, int every) {
  const std::size_t e = static_cast<std::size_t>(std::max(1, every));
  return std::max<std::size_t>(1, (steps + e - 1) / e);
}

std::string topview_gif(const Replay& r, const GifOptions& o) {
  const int band = 18;
  GifEncoder gif(o.width, o.height, topview_palette(o.colours), o.delay_cs);
  const TopViewLayout layout = topview_layout(r, 2, band + 2, o.width - 4, o.height - band - 4);
  const std::size_t frames = topview_gif_frames(r.steps.size(), o.every);
  const std::size_t e = static_cast<std::size_t>(std::max(1, o.every));
  auto surface = make_surface(o.width, o.height);
  std::string recent;  // the latest events, shown for a while
  int recent_age = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    const bool last = k + 1 == frames;
    const std::size_t step = r.steps.empty() ? 0 : (last ? r.steps.size() - 1 : k * e);
    // Events since the previous frame.
    if (!r.steps.empty()) {
      const std::size_t from = k == 0 ? 0 : (k - 1) * e + 1;
      for (std::size_t i = from; i <= step; ++i) {
        if (!r.steps[i].events.empty()) {
          recent = events_text(r.steps[i]);
          recent_age = 0;
        }
      }
    }
    const int t = r.steps.empty() ? 0 : r.steps[step].t;
    const std::string label = recent_age < 12 ? recent : "";
    ++recent_age;
    paint(surface.get(), [&](cairo_t* cr) {
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      draw_text(cr, 4, 13, fmt::format("{}  t = {}", r.name, t), 11, Align::kLeft, true);
      if (!label.empty()) {
        set_colour(cr, {0.80, 0.05, 0.10});
        draw_text(cr, o.width - 4, 13, label, 11, Align::kRight, true);
      }
      draw_topview(cr, r, layout, step);
    });
    gif.add_frame(surface.get(), last ? o.final_delay_cs : -1);
  }
  return gif.finish();
}

std::string camera_gif(const CameraTrial& trial, const GifOptions& o) {
  const auto robots = camera_robots(trial);
  std::set<int> time_set;
  for (const auto& f : trial.frames) time_set.insert(f.t);
  if (robots.empty() || time_set.empty()) return {};
  std::vector<int> times;
  const std::vector<int> all(time_set.begin(), time_set.end());
  const std::size_t e = static_cast<std::size_t>(std::max(1, o.every));
  for (std::size_t i = 0; i < all.size(); i += e) times.push_back(all[i]);
  if (times.back() != all.back()) times.push_back(all.back());
  std::map<std::pair<std::string, int>, const CameraFrame*> by_key;
  for (const auto& f : trial.frames) by_key.emplace(std::make_pair(f.robot, f.t), &f);

  const int cell_w = 160, cell_h = 120, band = 16;
  const int w = cell_w * static_cast<int>(robots.size()), h = cell_h + band;
  auto surface = make_surface(w, h);
  auto draw_time = [&](int t) {
    paint(surface.get(), [&](cairo_t* cr) {
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      for (std::size_t r = 0; r < robots.size(); ++r) {
        const double x = static_cast<double>(cell_w * static_cast<int>(r));
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
        draw_text(cr, x + 3, 12, fmt::format("{}  t = {}", robots[r], t), 10, Align::kLeft, true);
        auto it = by_key.find({robots[r], t});
        if (it == by_key.end()) {
          cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
          cairo_rectangle(cr, x, band, cell_w, cell_h);
          cairo_fill(cr);
          continue;
        }
        cairo_save(cr);
        cairo_rectangle(cr, x, band, cell_w, cell_h);
        cairo_clip(cr);
        draw_camera_frame(cr, *it->second, x, band, 1.0);
        cairo_restore(cr);
      }
    });
  };
  // Two passes: the palette from every frame's colours, then the encoding.
  ColourHistogram hist = make_histogram();
  for (int t : times) {
    draw_time(t);
    add_to_histogram(hist, surface.get());
  }
  const std::vector<Rgb8> reserved = {{255, 255, 255}, {25, 25, 25},   {255, 89, 0},
                                      {25, 230, 242},  {255, 25, 217}, {217, 217, 217}};
  GifEncoder gif(w, h, median_cut_palette(hist, o.colours, reserved), o.delay_cs * 2);
  for (std::size_t i = 0; i < times.size(); ++i) {
    draw_time(times[i]);
    gif.add_frame(surface.get(), i + 1 == times.size() ? o.final_delay_cs : -1);
  }
  return gif.finish();
}

}  // namespace cvarl::report
