// What the robots' cameras saw, like the paper's Figure 7(b): the rendered
// frames of a real-environment trial at key moments, with the segmentation
// drawn over them from the features (ball: box, goal: mouth quadrilateral
// and centroid, other robot: box and heading cue).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "cvarl/report/canvas.h"
#include "cvarl/report/run_data.h"

namespace cvarl::report {

// Normalised image coordinates ([-1, 1], y down) to pixels of a w x h image.
inline double image_px(double nx, double w) { return (nx + 1.0) * 0.5 * w; }

// Draws frame `f` with its top left at (x, y), `scale` times its size, the
// overlay on top; a grey "image missing" box when its PNG cannot be read.
// Returns the drawn width and height (of the PNG times scale).
struct DrawnSize {
  double width = 0, height = 0;
};
DrawnSize draw_camera_frame(cairo_t* cr, const CameraFrame& f, double x, double y, double scale);

// The robots in a trial, "shooter" first as in the paper, then by first
// appearance.
std::vector<std::string> camera_robots(const CameraTrial& trial);

// Up to `max_moments` times to show: the first and last frame, then frames at
// the replay's events (when `replay` is given), then evenly spaced ones.
std::vector<int> key_moments(const CameraTrial& trial, const Replay* replay,
                             std::size_t max_moments);

// A strip: a row per robot, a column per key moment. Empty figure (width 0)
// when the trial has no frames.
Figure camera_strip_figure(const CameraTrial& trial, const Replay* replay);

}  // namespace cvarl::report
