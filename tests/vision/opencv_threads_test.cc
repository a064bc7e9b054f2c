// OpenCV's thread count (cv::setNumThreads; by default one
// per core of the machine) does not change what the segmentation extracts.
// OpenCV runs colour conversion, thresholds and the connected components in
// parallel stripes; the component labels, their order (which breaks ties
// between equally large balls) and so every feature must be the same bits on
// 1, 2, 4 or 8 threads.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "cvarl/vision/segmentation.h"
#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

cv::Scalar rgb255(const std::array<double, 3>& c, double shade = 1.0) {
  return cv::Scalar(255 * c[0] * shade, 255 * c[1] * shade, 255 * c[2] * shade);
}

// Restores OpenCV's thread count when a test ends.
struct OpenCvThreads {
  OpenCvThreads() : saved(cv::getNumThreads()) {}
  ~OpenCvThreads() { cv::setNumThreads(saved); }
  int saved;
};

// False when this OpenCV has no parallel framework (then it ignores
// setNumThreads and runs everything on the calling thread).
bool opencv_runs_parallel() {
  cv::setNumThreads(4);
  return cv::getNumThreads() == 4;
}

// A busy 480 x 640 frame: balls of equal size in every band of rows (ties
// for "the largest orange component"), goal pieces, the other robot's body
// split by the ball, markers, and scattered single pixels of every colour.
cv::Mat busy_frame(const world::WorldSpec& spec, std::uint64_t seed) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(60, 85, 65));
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> x(0, 620), y(0, 460);
  for (int k = 0; k < 12; ++k) {
    cv::rectangle(img, cv::Rect(x(rng), 40 * k, 8, 8), rgb255(spec.ball.colour, 0.8), cv::FILLED);
  }
  for (int k = 0; k < 6; ++k) {
    cv::rectangle(img, cv::Rect(x(rng), y(rng), 20 + k, 6), rgb255(spec.goal.colour, 0.8),
                  cv::FILLED);
  }
  const world::RobotSpec& r = spec.robots[1];
  cv::rectangle(img, cv::Rect(200, 150, 90, 200), rgb255(r.colour, 0.6), cv::FILLED);
  cv::rectangle(img, cv::Rect(200, 240, 90, 8), cv::Scalar(60, 85, 65), cv::FILLED);  // split
  cv::rectangle(img, cv::Rect(245, 140, 45, 10), rgb255(r.marker_front, 0.9), cv::FILLED);
  cv::rectangle(img, cv::Rect(200, 140, 45, 10), rgb255(r.marker_back, 0.9), cv::FILLED);
  const cv::Scalar colours[] = {rgb255(spec.ball.colour, 0.8), rgb255(spec.goal.colour, 0.8),
                                rgb255(r.colour, 0.6), rgb255(r.marker_front, 0.9)};
  for (int k = 0; k < 3000; ++k) {
    const cv::Scalar& c = colours[k % 4];
    img.at<cv::Vec3b>(y(rng), x(rng)) =
        cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2]));
  }
  return img;
}

// The observation's bits, to compare exactly.
std::string bits(const world::Observation& o) {
  std::string s;
  for (const auto& f : o.targets) {
    s += std::to_string(f.visible) + ":";
    s.append(reinterpret_cast<const char*>(f.v.data()), f.v.size() * sizeof(double));
  }
  return s;
}

TEST(OpenCvThreads, ComponentLabelsAreTheSameOnEveryThreadCount) {
  OpenCvThreads restore;
  if (!opencv_runs_parallel()) GTEST_SKIP() << "OpenCV has no parallel framework here";
  const world::WorldSpec spec = testing::two_robot_spec();
  cv::Mat gray;
  cv::cvtColor(busy_frame(spec, 1), gray, cv::COLOR_RGB2GRAY);
  cv::Mat mask = gray > 90;
  cv::Mat ref_labels, ref_stats, ref_centroids;
  cv::setNumThreads(1);
  const int ref_count =
      cv::connectedComponentsWithStats(mask, ref_labels, ref_stats, ref_centroids, 8);
  ASSERT_GT(ref_count, 100);  // many components, across every stripe
  for (int threads : {2, 4, 8}) {
    cv::setNumThreads(threads);
    cv::Mat labels, stats, centroids;
    EXPECT_EQ(cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8), ref_count);
    EXPECT_EQ(cv::norm(labels, ref_labels, cv::NORM_INF), 0.0) << threads << " threads";
    EXPECT_EQ(cv::norm(stats, ref_stats, cv::NORM_INF), 0.0) << threads << " threads";
  }
}

TEST(OpenCvThreads, SegmentationFeaturesAreTheSameBitsOnEveryThreadCount) {
  OpenCvThreads restore;
  if (!opencv_runs_parallel()) GTEST_SKIP() << "OpenCV has no parallel framework here";
  const world::WorldSpec spec = testing::two_robot_spec();
  for (int median : {0, 3}) {
    SegmentationParams params;
    params.median_blur = median;
    for (std::uint64_t seed : {1, 2, 3}) {
      const cv::Mat img = busy_frame(spec, seed);
      cv::setNumThreads(1);
      Segmenter seg(palette_for(spec), params);
      world::Observation ref;
      seg.extract(img, 0, ref);
      ASSERT_EQ(ref.targets.size(), 3u);
      EXPECT_TRUE(ref.targets[0].visible && ref.targets[1].visible && ref.targets[2].visible)
          << "seed " << seed;
      for (int threads : {2, 4, 8}) {
        cv::setNumThreads(threads);
        Segmenter other(palette_for(spec), params);
        world::Observation got;
        other.extract(img, 0, got);
        EXPECT_TRUE(bits(got) == bits(ref))
            << threads << " threads, seed " << seed << ", median " << median;
      }
    }
  }
}

}  // namespace
}  // namespace cvarl::vision
