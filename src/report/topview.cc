#include "cvarl/report/topview.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cvarl/world/corner_fillets.h"

namespace cvarl::report {

namespace {

constexpr Rgb kField{0.80, 0.90, 0.76};
constexpr Rgb kLine{1.0, 1.0, 1.0};
constexpr Rgb kWall{0.30, 0.30, 0.30};
constexpr Rgb kGoal{0.98, 0.86, 0.25};
constexpr Rgb kBall{0.93, 0.45, 0.05};
constexpr Rgb kCollision{0.80, 0.05, 0.10};
constexpr Rgb kGoalEvent{0.10, 0.10, 0.10};
constexpr Rgb kOut{0.45, 0.45, 0.45};
constexpr double kGoalDepth = 0.18;  // drawn depth of the goal box, metres

Marker event_marker(const std::string& e) {
  if (e == "pass") return Marker::kTriangle;
  if (e == "goal" || e == "shot") return Marker::kStar;
  if (e == "collision") return Marker::kCross;
  if (e == "ball_out") return Marker::kSquare;
  return Marker::kRing;
}

Rgb event_colour(const std::string& e) {
  if (e == "pass") return robot_colour(0);
  if (e == "goal" || e == "shot") return kGoalEvent;
  if (e == "collision") return kCollision;
  return kOut;
}

void draw_field(cairo_t* cr, const Replay& r, const TopViewLayout& L) {
  const double hl = r.field_length / 2, hw = r.field_width / 2, gw = r.goal_width / 2;
  // Goal box behind the wall.
  set_colour(cr, kGoal);
  cairo_rectangle(cr, L.px(hl), L.py(gw), kGoalDepth * L.scale, r.goal_width * L.scale);
  cairo_fill(cr);
  set_colour(cr, kField);
  cairo_rectangle(cr, L.px(-hl), L.py(hw), r.field_length * L.scale, r.field_width * L.scale);
  cairo_fill(cr);
  // Centre line and circle.
  set_colour(cr, kLine);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, L.px(0), L.py(hw));
  cairo_line_to(cr, L.px(0), L.py(-hw));
  cairo_stroke(cr);
  cairo_arc(cr, L.px(0), L.py(0), 0.3 * L.scale, 0, 2 * M_PI);
  cairo_stroke(cr);
  // Walls, open at the goal mouth; corner fillets cut the corners at 45
  // degrees.
  set_colour(cr, kWall);
  const double c = r.corner_fillet;
  // Corner (sx, sy)'s outline from the side wall to the end wall.
  auto outline = [&](int sx, int sy) {
    return world::fillet_outline(r.field_length, r.field_width, c, sx, sy);
  };
  if (c > 0) {
    for (int sx : {1, -1}) {
      for (int sy : {1, -1}) {
        cairo_move_to(cr, L.px(sx * hl), L.py(sy * hw));
        for (const auto& v : outline(sx, sy)) cairo_line_to(cr, L.px(v[0]), L.py(v[1]));
        cairo_close_path(cr);
        cairo_fill(cr);
      }
    }
  }
  cairo_set_line_width(cr, 3);
  cairo_move_to(cr, L.px(hl), L.py(gw));
  if (c > 0) {
    // Round the field from the goal's upper post: each corner's outline in
    // the order the walk meets it.
    const int corners[4][3] = {{1, 1, -1}, {-1, 1, 1}, {-1, -1, -1}, {1, -1, 1}};
    for (const auto& k : corners) {
      auto v = outline(k[0], k[1]);
      if (k[2] < 0) std::reverse(v.begin(), v.end());
      for (const auto& p : v) cairo_line_to(cr, L.px(p[0]), L.py(p[1]));
    }
  } else {
    cairo_line_to(cr, L.px(hl), L.py(hw));
    cairo_line_to(cr, L.px(-hl), L.py(hw));
    cairo_line_to(cr, L.px(-hl), L.py(-hw));
    cairo_line_to(cr, L.px(hl), L.py(-hw));
  }
  cairo_line_to(cr, L.px(hl), L.py(-gw));
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, L.px(hl), L.py(gw), kGoalDepth * L.scale, r.goal_width * L.scale);
  cairo_stroke(cr);
}

void draw_robot(cairo_t* cr, const ReplayRobot& rb, const Pose& p, const TopViewLayout& L,
                const Rgb& c, bool filled) {
  cairo_save(cr);
  cairo_translate(cr, L.px(p.x), L.py(p.y));
  cairo_rotate(cr, -p.theta);
  const double l = rb.length * L.scale, w = rb.width * L.scale;
  cairo_rectangle(cr, -l / 2, -w / 2, l, w);
  set_colour(cr, c, filled ? 0.9 : 0.0);
  if (filled) cairo_fill_preserve(cr);
  set_colour(cr, filled ? Rgb{0.1, 0.1, 0.1} : c);
  cairo_set_line_width(cr, filled ? 1.2 : 1.8);
  if (!filled) {
    const double d[] = {3, 2};
    cairo_set_dash(cr, d, 2, 0);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  // Heading: a white wedge at the front.
  cairo_move_to(cr, l / 2, 0);
  cairo_line_to(cr, l / 2 - std::min(l, w) * 0.45, -w * 0.25);
  cairo_line_to(cr, l / 2 - std::min(l, w) * 0.45, w * 0.25);
  cairo_close_path(cr);
  set_colour(cr, filled ? Rgb{1, 1, 1} : c);
  cairo_fill(cr);
  cairo_restore(cr);
}

}  // namespace

Rgb robot_colour(std::size_t robot_index) {
  static const Rgb kRobots[] = {
      {0.00, 0.40, 0.75}, {0.80, 0.20, 0.55}, {0.00, 0.55, 0.40}, {0.45, 0.30, 0.70}};
  return kRobots[robot_index % 4];
}

std::vector<Rgb> topview_colours() {
  std::vector<Rgb> c = {{1, 1, 1}, {0.1, 0.1, 0.1}, kField,     kLine, kWall,
                        kGoal,     kBall,           kCollision, kOut,  {0.6, 0.6, 0.6}};
  for (std::size_t i = 0; i < 4; ++i) c.push_back(robot_colour(i));
  return c;
}

TopViewLayout topview_layout(const Replay& r, double left, double top, double width,
                             double height) {
  const double span_x = r.field_length + 2 * kGoalDepth + 0.1;
  const double span_y = r.field_width + 0.1;
  TopViewLayout L;
  L.scale = std::min(width / span_x, height / span_y);
  L.centre_x = left + width / 2;
  L.centre_y = top + height / 2;
  return L;
}

void draw_topview(cairo_t* cr, const Replay& r, const TopViewLayout& L, std::size_t upto) {
  draw_field(cr, r, L);
  if (r.steps.empty()) return;
  upto = std::min(upto, r.steps.size() - 1);
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // Robots' paths.
  for (std::size_t k = 0; k < r.robots.size(); ++k) {
    draw_robot(cr, r.robots[k], r.steps.front().robots[k], L, robot_colour(k), false);
    set_colour(cr, robot_colour(k));
    cairo_set_line_width(cr, 2.2);
    for (std::size_t i = 0; i <= upto; ++i) {
      const Pose& p = r.steps[i].robots[k];
      if (i == 0)
        cairo_move_to(cr, L.px(p.x), L.py(p.y));
      else
        cairo_line_to(cr, L.px(p.x), L.py(p.y));
    }
    cairo_stroke(cr);
  }
  // Ball path, dashed.
  set_colour(cr, kBall);
  cairo_set_line_width(cr, 1.8);
  const double dash[] = {5, 3};
  cairo_set_dash(cr, dash, 2, 0);
  for (std::size_t i = 0; i <= upto; ++i) {
    const auto& s = r.steps[i];
    if (i == 0)
      cairo_move_to(cr, L.px(s.ball_x), L.py(s.ball_y));
    else
      cairo_line_to(cr, L.px(s.ball_x), L.py(s.ball_y));
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  // Robots and ball now.
  for (std::size_t k = 0; k < r.robots.size(); ++k) {
    draw_robot(cr, r.robots[k], r.steps[upto].robots[k], L, robot_colour(k), true);
  }
  set_colour(cr, kBall);
  cairo_arc(cr, L.px(r.steps[upto].ball_x), L.py(r.steps[upto].ball_y),
            std::max(3.0, r.ball_radius * L.scale), 0, 2 * M_PI);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  // Events where they happened.
  for (std::size_t i = 0; i <= upto; ++i) {
    const auto& s = r.steps[i];
    for (const auto& e : s.events) {
      double x = s.ball_x, y = s.ball_y;
      if (e == "collision" && s.robots.size() >= 2) {
        x = (s.robots[0].x + s.robots[1].x) / 2;
        y = (s.robots[0].y + s.robots[1].y) / 2;
      }
      draw_marker(cr, L.px(x), L.py(y), event_marker(e), 13, event_colour(e));
    }
  }
  cairo_restore(cr);
}

Figure topview_figure(const Replay& r) {
  Figure f{640, 560, nullptr};
  f.draw = [r](cairo_t* cr) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    const int last_t = r.steps.empty() ? 0 : r.steps.back().t;
    draw_text(cr, 320, 24,
              fmt::format("Top view: {} ({} world, {} steps)", r.name,
                          r.world == "real" ? "real" : "simulation", last_t),
              15, Align::kCentre, true);
    const TopViewLayout L = topview_layout(r, 10, 40, 620, 420);
    draw_topview(cr, r, L, r.steps.empty() ? 0 : r.steps.size() - 1);
    std::vector<LegendEntry> legend;
    for (std::size_t k = 0; k < r.robots.size(); ++k) {
      legend.push_back({r.robots[k].name + " path", robot_colour(k)});
    }
    legend.push_back({"ball path", kBall, true});
    std::vector<LegendEntry> events = {
        {"pass", event_colour("pass"), false, true, Marker::kTriangle},
        {"goal", kGoalEvent, false, true, Marker::kStar},
        {"collision", kCollision, false, true, Marker::kCross},
        {"ball out", kOut, false, true, Marker::kSquare}};
    draw_legend(cr, 40, 470, legend, 11);
    draw_legend(cr, 250, 470, events, 11);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    draw_text(cr, 430, 484, "dashed outline: start pose", 11);
    draw_text(cr, 430, 500, "filled: final pose", 11);
    draw_text(cr, 430, 516, "goal on the right", 11);
  };
  return f;
}

}  // namespace cvarl::report
