// Colour segmentation of a camera image into the per-target features of
// world/types.h, the same encoding as the analytic camera
// (vision/pinhole_camera.h): OpenCV HSV thresholds around each target's
// known colour, connected components with minimum areas (docs/real.md).
//
//   ball  (4): box centre x, y and box width, height of the largest orange
//              component;
//   goal (11): the 4 mouth corners (bottom-left, top-left, top-right,
//              bottom-right: the yellow pixels' extreme points along the
//              image diagonals), centroid x, y and area fraction of the
//              yellow pixels;
//   robot (5): box centre x, y, width, height of the robot's body and marker
//              colours, and the heading cue (x of the front marker pixels'
//              centroid - x of the back marker pixels') / box width, 0 when
//              either marker shows fewer than min_marker_px pixels.
// Too few pixels: out of view (visible = false, every entry 0).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::vision {

// Pixels of one colour. Chromatic: hue within hue_tol of the colour's hue
// (circular), saturation and value at least the minimums. Achromatic (a
// grey or black robot body): saturation at most max_sat, value within
// [min_val, max_val]. OpenCV units: hue 0..180 (degrees / 2), saturation
// and value 0..255.
struct ColourClass {
  int hue = 0;
  int hue_tol = 7;
  int min_sat = 110;
  int min_val = 40;
  bool achromatic = false;
  int max_sat = 255;
  int max_val = 255;
};

// A class for an RGB colour in [0, 1]: its hue, the given tolerance, and
// minimum saturation at `sat_fraction` of the colour's own saturation.
ColourClass colour_class(const std::array<double, 3>& rgb, int hue_tol = 7,
                         double sat_fraction = 0.45);

struct SegmentationParams {
  int min_ball_px = 4;    // a ball component smaller than this is out of view
  int min_goal_px = 6;    // yellow pixels needed for a visible goal
  int min_robot_px = 6;   // body + marker pixels needed for a visible robot
  int min_marker_px = 2;  // per marker, for a heading cue
  int min_blob_px = 2;    // goal/robot components smaller than this are noise
  int median_blur = 0;    // 0, or an odd aperture applied before thresholding
};

struct Palette {
  ColourClass ball, goal;
  struct Robot {
    ColourClass body, front, back;
  };
  std::vector<Robot> robots;
};

// The palette of a world: ball, goal and every robot's body and markers.
Palette palette_for(const world::WorldSpec& spec);

class Segmenter {
 public:
  Segmenter(Palette palette, SegmentationParams params);
  // `rgb`: CV_8UC3, RGB order, top row first. Fills `out` for observer
  // `robot` in the order ball, goal, then every other robot ascending.
  void extract(const cv::Mat& rgb, int robot, world::Observation& out);
  const SegmentationParams& params() const { return params_; }

 private:
  void ball(world::Features& f);
  void goal(world::Features& f);
  void other_robot(int target, world::Features& f);

  Palette palette_;
  SegmentationParams params_;
  cv::Mat blurred_, hsv_, mask_, mask2_, labels_, stats_, centroids_;
  cv::Mat front_, back_;
};

}  // namespace cvarl::vision
