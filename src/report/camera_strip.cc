#include "cvarl/report/camera_strip.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

namespace cvarl::report {

namespace {

constexpr Rgb kBallBox{1.0, 0.35, 0.0};
constexpr Rgb kGoalBox{0.1, 0.9, 0.95};
constexpr Rgb kRobotBox{1.0, 0.1, 0.85};
constexpr double kScale = 1.5;
constexpr int kFrameW = 160, kFrameH = 120;

void draw_box(cairo_t* cr, double x0, double y0, double sw, double sh,
              const std::vector<double>& f) {
  const double cx = x0 + image_px(f[0], sw), cy = y0 + image_px(f[1], sh);
  const double w = f[2] * sw, h = f[3] * sh;
  cairo_rectangle(cr, cx - w / 2, cy - h / 2, w, h);
  cairo_stroke(cr);
  cairo_move_to(cr, cx - 3, cy);
  cairo_line_to(cr, cx + 3, cy);
  cairo_move_to(cr, cx, cy - 3);
  cairo_line_to(cr, cx, cy + 3);
  cairo_stroke(cr);
}

void draw_overlay(cairo_t* cr, const CameraFrame& f, double x0, double y0, double sw, double sh) {
  cairo_save(cr);
  cairo_rectangle(cr, x0, y0, sw, sh);
  cairo_clip(cr);
  cairo_set_line_width(cr, 1.5);
  std::string unseen;
  for (const auto& t : f.targets) {
    if (!t.visible) {
      unseen += (unseen.empty() ? "" : ", ") + t.kind;
      continue;
    }
    if (t.kind == "ball" && t.features.size() >= 4) {
      set_colour(cr, kBallBox);
      draw_box(cr, x0, y0, sw, sh, t.features);
    } else if (t.kind == "robot" && t.features.size() >= 5) {
      set_colour(cr, kRobotBox);
      draw_box(cr, x0, y0, sw, sh, t.features);
      // Heading cue: an arrow from the centre, sideways by cue * half the box.
      const double cx = x0 + image_px(t.features[0], sw), cy = y0 + image_px(t.features[1], sh);
      const double dx = t.features[4] * t.features[2] * sw / 2;
      cairo_move_to(cr, cx, cy);
      cairo_line_to(cr, cx + dx, cy);
      cairo_stroke(cr);
      cairo_arc(cr, cx + dx, cy, 2.5, 0, 2 * M_PI);
      cairo_fill(cr);
    } else if (t.kind == "goal" && t.features.size() >= 11) {
      set_colour(cr, kGoalBox);
      for (int k = 0; k < 4; ++k) {
        const double px = x0 + image_px(t.features[2 * k], sw);
        const double py = y0 + image_px(t.features[2 * k + 1], sh);
        if (k == 0)
          cairo_move_to(cr, px, py);
        else
          cairo_line_to(cr, px, py);
      }
      cairo_close_path(cr);
      cairo_stroke(cr);
      for (int k = 0; k < 4; ++k) {
        cairo_arc(cr, x0 + image_px(t.features[2 * k], sw),
                  y0 + image_px(t.features[2 * k + 1], sh), 2.2, 0, 2 * M_PI);
        cairo_fill(cr);
      }
      const double cx = x0 + image_px(t.features[8], sw), cy = y0 + image_px(t.features[9], sh);
      cairo_move_to(cr, cx - 4, cy - 4);
      cairo_line_to(cr, cx + 4, cy + 4);
      cairo_move_to(cr, cx - 4, cy + 4);
      cairo_line_to(cr, cx + 4, cy - 4);
      cairo_stroke(cr);
    }
  }
  if (!unseen.empty()) {
    cairo_set_source_rgba(cr, 0, 0, 0, 0.55);
    cairo_rectangle(cr, x0, y0 + sh - 14, sw, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    draw_text(cr, x0 + 3, y0 + sh - 3.5, "not seen: " + unseen, 9);
  }
  cairo_restore(cr);
}

}  // namespace

DrawnSize draw_camera_frame(cairo_t* cr, const CameraFrame& f, double x, double y, double scale) {
  cairo_surface_t* img = cairo_image_surface_create_from_png(f.image.c_str());
  const bool ok = cairo_surface_status(img) == CAIRO_STATUS_SUCCESS;
  const double w = (ok ? cairo_image_surface_get_width(img) : kFrameW) * scale;
  const double h = (ok ? cairo_image_surface_get_height(img) : kFrameH) * scale;
  cairo_save(cr);
  if (ok) {
    cairo_translate(cr, x, y);
    cairo_scale(cr, scale, scale);
    cairo_set_source_surface(cr, img, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, 0, 0, w / scale, h / scale);
    cairo_fill(cr);
  } else {
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_rectangle(cr, x, y, w, h);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    draw_text(cr, x + w / 2, y + h / 2, "image missing: " + f.image.filename().string(), 10,
              Align::kCentre);
  }
  cairo_restore(cr);
  cairo_surface_destroy(img);
  draw_overlay(cr, f, x, y, w, h);
  return {w, h};
}

std::vector<std::string> camera_robots(const CameraTrial& trial) {
  std::vector<std::string> robots;
  for (const auto& f : trial.frames) {
    if (std::find(robots.begin(), robots.end(), f.robot) == robots.end()) robots.push_back(f.robot);
  }
  auto it = std::find(robots.begin(), robots.end(), "shooter");
  if (it != robots.end()) std::rotate(robots.begin(), it, it + 1);
  return robots;
}

std::vector<int> key_moments(const CameraTrial& trial, const Replay* replay,
                             std::size_t max_moments) {
  std::set<int> times;
  for (const auto& f : trial.frames) times.insert(f.t);
  if (times.empty() || max_moments == 0) return {};
  const std::vector<int> all(times.begin(), times.end());
  std::set<int> chosen = {all.front(), all.back()};
  auto nearest = [&](int t) {
    return *std::min_element(all.begin(), all.end(),
                             [t](int a, int b) { return std::abs(a - t) < std::abs(b - t); });
  };
  if (replay != nullptr) {
    for (const auto& s : replay->steps) {
      if (!s.events.empty() && chosen.size() < max_moments) chosen.insert(nearest(s.t));
    }
  }
  // Fill with evenly spaced frames until full (or out of frames).
  for (std::size_t parts = 2; chosen.size() < std::min(max_moments, all.size()); ++parts) {
    for (std::size_t k = 1; k < parts && chosen.size() < max_moments; ++k) {
      chosen.insert(all[k * (all.size() - 1) / parts]);
    }
    if (parts > all.size() + 2) break;
  }
  return {chosen.begin(), chosen.end()};
}

Figure camera_strip_figure(const CameraTrial& trial, const Replay* replay) {
  const auto robots = camera_robots(trial);
  const auto moments = key_moments(trial, replay, 6);
  if (robots.empty() || moments.empty()) return {};
  const double cell_w = kFrameW * kScale + 8, cell_h = kFrameH * kScale + 20;
  const double label_w = 70, top = 40;
  Figure fig{static_cast<int>(label_w + cell_w * static_cast<double>(moments.size()) + 8),
             static_cast<int>(top + cell_h * static_cast<double>(robots.size()) + 30), nullptr};
  std::map<std::pair<std::string, int>, CameraFrame> by_key;
  for (const auto& f : trial.frames) by_key.emplace(std::make_pair(f.robot, f.t), f);
  std::map<int, std::vector<std::string>> events;
  if (replay != nullptr) {
    for (const auto& s : replay->steps) {
      for (const auto& e : s.events) events[s.t].push_back(e);
    }
  }
  const std::string name = trial.name;
  fig.draw = [=](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, fig.width / 2.0, 24,
              "Camera frames of " + name + " with the segmentation drawn over", 15, Align::kCentre,
              true);
    for (std::size_t r = 0; r < robots.size(); ++r) {
      const double y = top + cell_h * static_cast<double>(r);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      draw_text(cr, 8, y + 20 + kFrameH * kScale / 2, robots[r], 12, Align::kLeft, true);
      for (std::size_t c = 0; c < moments.size(); ++c) {
        const double x = label_w + cell_w * static_cast<double>(c);
        cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
        std::string label = fmt::format("t = {}", moments[c]);
        auto ev = events.find(moments[c]);
        if (ev != events.end()) {
          for (const auto& e : ev->second) label += " " + e;
        }
        draw_text(cr, x, y + 14, label, 10);
        auto it = by_key.find({robots[r], moments[c]});
        if (it == by_key.end()) {
          cairo_set_source_rgb(cr, 0.92, 0.92, 0.92);
          cairo_rectangle(cr, x, y + 18, kFrameW * kScale, kFrameH * kScale);
          cairo_fill(cr);
          cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
          draw_text(cr, x + kFrameW * kScale / 2, y + 18 + kFrameH * kScale / 2, "no frame", 10,
                    Align::kCentre);
          continue;
        }
        draw_camera_frame(cr, it->second, x, y + 18, kScale);
      }
    }
    std::vector<LegendEntry> legend = {
        {"ball box", kBallBox}, {"goal mouth", kGoalBox}, {"robot box, heading cue", kRobotBox}};
    double lx = label_w;
    for (const auto& e : legend) {
      set_colour(cr, e.colour);
      cairo_set_line_width(cr, 2);
      cairo_rectangle(cr, lx, fig.height - 20, 14, 10);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      draw_text(cr, lx + 20, fig.height - 11, e.label, 11);
      lx += 190;
    }
  };
  return fig;
}

}  // namespace cvarl::report
