// Top view of a sample trial, like the paper's Figure 7(a): the field, the
// goal on the wall x = +length/2, each robot's path (start pose outlined,
// pose at the last drawn step filled), the ball's path (dashed), and the
// events marked where they happened (pass: triangle at the ball, goal: star,
// collision: cross between the robots, ball out: square).
#pragma once

#include <cstddef>
#include <vector>

#include "cvarl/report/canvas.h"
#include "cvarl/report/run_data.h"

namespace cvarl::report {

// Field metres to picture pixels: x to the right (toward the goal), y up.
struct TopViewLayout {
  double scale = 1;                   // pixels per metre
  double centre_x = 0, centre_y = 0;  // pixel of the field origin
  double px(double x) const { return centre_x + x * scale; }
  double py(double y) const { return centre_y - y * scale; }
};

// Fits the field (and the goal behind it) into the box, keeping its aspect.
TopViewLayout topview_layout(const Replay& r, double left, double top, double width, double height);

// Draws steps [0, upto] of the trial (upto clamped to the last step).
void draw_topview(cairo_t* cr, const Replay& r, const TopViewLayout& layout, std::size_t upto);

// The whole trial with a title and a legend (640 x 560).
Figure topview_figure(const Replay& r);

// Colours a robot, the ball, the field... are drawn in (for GIF palettes).
Rgb robot_colour(std::size_t robot_index);
std::vector<Rgb> topview_colours();

}  // namespace cvarl::report
