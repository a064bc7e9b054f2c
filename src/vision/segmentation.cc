// Colour segmentation into features (vision/segmentation.h, docs/real.md).
#include "cvarl/vision/segmentation.h"

#include <algorithm>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace cvarl::vision {
namespace {

void set_invisible(world::Features& f) {
  f.visible = false;
  f.v.fill(0.0);
}

// mask = pixels of `hsv` in class c (hue ranges wrap around 0/180).
void threshold(const cv::Mat& hsv, const ColourClass& c, cv::Mat& mask, cv::Mat& scratch) {
  if (c.achromatic) {
    cv::inRange(hsv, cv::Scalar(0, 0, c.min_val), cv::Scalar(179, c.max_sat, c.max_val), mask);
    return;
  }
  const int lo = c.hue - c.hue_tol, hi = c.hue + c.hue_tol;
  if (lo >= 0 && hi < 180) {
    cv::inRange(hsv, cv::Scalar(lo, c.min_sat, c.min_val), cv::Scalar(hi, 255, 255), mask);
    return;
  }
  const int a = (lo + 180) % 180, b = hi % 180;  // [a, 179] and [0, b]
  cv::inRange(hsv, cv::Scalar(a, c.min_sat, c.min_val), cv::Scalar(179, 255, 255), mask);
  cv::inRange(hsv, cv::Scalar(0, c.min_sat, c.min_val), cv::Scalar(b, 255, 255), scratch);
  cv::bitwise_or(mask, scratch, mask);
}

// Components worth keeping: at least min_blob pixels and at least
// kKeepFraction of the largest (specks at wall edges and noise go; the two
// halves of a robot split by an occluding ball stay).
constexpr double kKeepFraction = 0.15;

std::vector<char> significant(const cv::Mat& stats, int count, int min_blob) {
  int largest = 0;
  for (int l = 1; l < count; ++l) largest = std::max(largest, stats.at<int>(l, cv::CC_STAT_AREA));
  const double floor_area = std::max<double>(min_blob, kKeepFraction * largest);
  std::vector<char> keep(count, 0);
  for (int l = 1; l < count; ++l) keep[l] = stats.at<int>(l, cv::CC_STAT_AREA) >= floor_area;
  return keep;
}

double norm_x(double u, int width) { return (u - 0.5 * width) / (0.5 * width); }
double norm_y(double v, int height) { return (v - 0.5 * height) / (0.5 * height); }

}  // namespace

Segmenter::Segmenter(Palette palette, SegmentationParams params)
    : palette_(std::move(palette)), params_(params) {}

void Segmenter::extract(const cv::Mat& rgb, int robot, world::Observation& out) {
  const cv::Mat* src = &rgb;
  if (params_.median_blur >= 3) {
    cv::medianBlur(rgb, blurred_, params_.median_blur);
    src = &blurred_;
  }
  cv::cvtColor(*src, hsv_, cv::COLOR_RGB2HSV);
  world::lay_out_observation(robot, static_cast<int>(palette_.robots.size()), out);
  ball(out.targets[0]);
  goal(out.targets[1]);
  for (size_t k = 2; k < out.targets.size(); ++k) other_robot(out.targets[k].robot, out.targets[k]);
}

// The largest orange component; its bounding box gives centre and size
// (like the analytic camera's clipped image box of the sphere).
void Segmenter::ball(world::Features& f) {
  threshold(hsv_, palette_.ball, mask_, mask2_);
  const int count = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8);
  int best = -1, best_area = 0;
  for (int l = 1; l < count; ++l) {
    const int area = stats_.at<int>(l, cv::CC_STAT_AREA);
    if (area > best_area) best = l, best_area = area;
  }
  if (best < 0 || best_area < params_.min_ball_px) return set_invisible(f);
  const int x = stats_.at<int>(best, cv::CC_STAT_LEFT), y = stats_.at<int>(best, cv::CC_STAT_TOP);
  const int w = stats_.at<int>(best, cv::CC_STAT_WIDTH),
            h = stats_.at<int>(best, cv::CC_STAT_HEIGHT);
  f.visible = true;
  f.v.fill(0.0);
  f.v[0] = norm_x(x + 0.5 * w, mask_.cols);
  f.v[1] = norm_y(y + 0.5 * h, mask_.rows);
  f.v[2] = static_cast<double>(w) / mask_.cols;
  f.v[3] = static_cast<double>(h) / mask_.rows;
}

// Significant yellow components (see significant()). Each corner is the
// pixel corner furthest along an image diagonal: bottom-left maximises
// v - u, top-left -(u + v), top-right u - v, bottom-right u + v.
void Segmenter::goal(world::Features& f) {
  threshold(hsv_, palette_.goal, mask_, mask2_);
  const int count = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8);
  const std::vector<char> keep = significant(stats_, count, params_.min_blob_px);
  static constexpr int kDir[4][2] = {{-1, 1}, {-1, -1}, {1, -1}, {1, 1}};
  double best[4];
  int corner[4][2] = {};
  std::fill(best, best + 4, -std::numeric_limits<double>::infinity());
  double su = 0, sv = 0;
  int area = 0;
  for (int r = 0; r < labels_.rows; ++r) {
    const int* row = labels_.ptr<int>(r);
    for (int c = 0; c < labels_.cols; ++c) {
      if (!keep[row[c]]) continue;
      ++area;
      su += c + 0.5;
      sv += r + 0.5;
      for (int k = 0; k < 4; ++k) {
        const int u = c + (kDir[k][0] > 0 ? 1 : 0), v = r + (kDir[k][1] > 0 ? 1 : 0);
        const double score = kDir[k][0] * u + kDir[k][1] * v;
        if (score > best[k]) best[k] = score, corner[k][0] = u, corner[k][1] = v;
      }
    }
  }
  if (area < params_.min_goal_px) return set_invisible(f);
  f.visible = true;
  f.v.fill(0.0);
  for (int k = 0; k < 4; ++k) {
    f.v[2 * k] = norm_x(corner[k][0], mask_.cols);
    f.v[2 * k + 1] = norm_y(corner[k][1], mask_.rows);
  }
  f.v[8] = norm_x(su / area, mask_.cols);
  f.v[9] = norm_y(sv / area, mask_.rows);
  f.v[10] = static_cast<double>(area) / (mask_.cols * mask_.rows);
}

// Body and marker colours of robot `target` together; the box spans every
// significant component (an occluding ball may split it in two).
void Segmenter::other_robot(int target, world::Features& f) {
  const Palette::Robot& pal = palette_.robots[target];
  threshold(hsv_, pal.front, front_, mask2_);
  threshold(hsv_, pal.back, back_, mask2_);
  threshold(hsv_, pal.body, mask_, mask2_);
  cv::bitwise_or(mask_, front_, mask_);
  cv::bitwise_or(mask_, back_, mask_);
  const int count = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8);
  int x0 = mask_.cols, y0 = mask_.rows, x1 = -1, y1 = -1, area = 0;
  const std::vector<char> keep = significant(stats_, count, params_.min_blob_px);
  for (int l = 1; l < count; ++l) {
    if (!keep[l]) continue;
    area += stats_.at<int>(l, cv::CC_STAT_AREA);
    const int x = stats_.at<int>(l, cv::CC_STAT_LEFT), y = stats_.at<int>(l, cv::CC_STAT_TOP);
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x + stats_.at<int>(l, cv::CC_STAT_WIDTH));
    y1 = std::max(y1, y + stats_.at<int>(l, cv::CC_STAT_HEIGHT));
  }
  if (area < params_.min_robot_px) return set_invisible(f);
  double fu = 0, bu = 0;
  int fn = 0, bn = 0;
  for (int r = y0; r < y1; ++r) {
    const int* lab = labels_.ptr<int>(r);
    const unsigned char* fm = front_.ptr<unsigned char>(r);
    const unsigned char* bm = back_.ptr<unsigned char>(r);
    for (int c = x0; c < x1; ++c) {
      if (!keep[lab[c]]) continue;
      if (fm[c]) fu += c + 0.5, ++fn;
      if (bm[c]) bu += c + 0.5, ++bn;
    }
  }
  const int w = x1 - x0, h = y1 - y0;
  f.visible = true;
  f.v.fill(0.0);
  f.v[0] = norm_x(0.5 * (x0 + x1), mask_.cols);
  f.v[1] = norm_y(0.5 * (y0 + y1), mask_.rows);
  f.v[2] = static_cast<double>(w) / mask_.cols;
  f.v[3] = static_cast<double>(h) / mask_.rows;
  if (fn >= params_.min_marker_px && bn >= params_.min_marker_px) {
    f.v[4] = std::clamp((fu / fn - bu / bn) / w, -1.0, 1.0);
  }
}

}  // namespace cvarl::vision
