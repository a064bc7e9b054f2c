// Segmentation of synthetic OpenCV drawings with known geometry.
#include "cvarl/vision/segmentation.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

cv::Scalar rgb255(const std::array<double, 3>& c, double shade = 1.0) {
  return cv::Scalar(255 * c[0] * shade, 255 * c[1] * shade, 255 * c[2] * shade);
}

class SegmentationTest : public ::testing::Test {
 protected:
  SegmentationTest()
      : spec_(testing::two_robot_spec()),
        seg_(palette_for(spec_), SegmentationParams{}),
        img_(120, 160, CV_8UC3, cv::Scalar(0.3 * 255 * 0.7, 0.42 * 255 * 0.7, 0.32 * 255 * 0.7)) {}
  world::WorldSpec spec_;
  Segmenter seg_;
  cv::Mat img_;  // RGB
  world::Observation out_;
};

TEST_F(SegmentationTest, RectanglesGiveExactFeatures) {
  // Goal: the yellow rectangle [40, 120) x [10, 40).
  cv::rectangle(img_, cv::Rect(40, 10, 80, 30), rgb255(spec_.goal.colour, 0.8), cv::FILLED);
  // Ball: an orange square [70, 80) x [60, 70).
  cv::rectangle(img_, cv::Rect(70, 60, 10, 10), rgb255(spec_.ball.colour, 0.7), cv::FILLED);
  // Robot 1 (seen by robot 0): body [100, 140) x [80, 100), front marker
  // on its right half of the top strip, back marker on its left half.
  const world::RobotSpec& r = spec_.robots[1];
  cv::rectangle(img_, cv::Rect(100, 80, 40, 20), rgb255(r.colour, 0.6), cv::FILLED);
  cv::rectangle(img_, cv::Rect(120, 76, 20, 4), rgb255(r.marker_front, 0.9), cv::FILLED);
  cv::rectangle(img_, cv::Rect(100, 76, 20, 4), rgb255(r.marker_back, 0.9), cv::FILLED);
  seg_.extract(img_, 0, out_);
  ASSERT_EQ(out_.targets.size(), 3u);

  const world::Features& ball = out_.targets[0];
  ASSERT_TRUE(ball.visible);
  EXPECT_DOUBLE_EQ(ball.v[0], (75.0 - 80) / 80);
  EXPECT_DOUBLE_EQ(ball.v[1], (65.0 - 60) / 60);
  EXPECT_DOUBLE_EQ(ball.v[2], 10.0 / 160);
  EXPECT_DOUBLE_EQ(ball.v[3], 10.0 / 120);

  const world::Features& goal = out_.targets[1];
  ASSERT_TRUE(goal.visible);
  const double corners[4][2] = {{40, 40}, {40, 10}, {120, 10}, {120, 40}};  // BL TL TR BR
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(goal.v[2 * k], (corners[k][0] - 80) / 80) << k;
    EXPECT_DOUBLE_EQ(goal.v[2 * k + 1], (corners[k][1] - 60) / 60) << k;
  }
  EXPECT_NEAR(goal.v[8], (80.0 - 80) / 80, 1e-12);
  EXPECT_NEAR(goal.v[9], (25.0 - 60) / 60, 1e-12);
  EXPECT_DOUBLE_EQ(goal.v[10], 80.0 * 30 / (160 * 120));

  const world::Features& robot = out_.targets[2];
  ASSERT_TRUE(robot.visible);
  EXPECT_EQ(robot.robot, 1);
  EXPECT_DOUBLE_EQ(robot.v[0], (120.0 - 80) / 80);
  EXPECT_DOUBLE_EQ(robot.v[1], (88.0 - 60) / 60);
  EXPECT_DOUBLE_EQ(robot.v[2], 40.0 / 160);
  EXPECT_DOUBLE_EQ(robot.v[3], 24.0 / 120);
  EXPECT_DOUBLE_EQ(robot.v[4], (130.0 - 110.0) / 40);  // front on the right
}

TEST_F(SegmentationTest, CircleBoxIsCentredOnTheCircle) {
  cv::circle(img_, cv::Point(50, 70), 9, rgb255(spec_.ball.colour), cv::FILLED);
  seg_.extract(img_, 0, out_);
  const world::Features& ball = out_.targets[0];
  ASSERT_TRUE(ball.visible);
  // Pixel centres: the circle covers columns 41..59, so its box centre is 50.5.
  EXPECT_NEAR(ball.v[0] * 80 + 80, 50.5, 1e-9);
  EXPECT_NEAR(ball.v[1] * 60 + 60, 70.5, 1e-9);
  EXPECT_NEAR(ball.v[2] * 160, 19, 1e-9);
}

TEST_F(SegmentationTest, EmptyOrTinyTargetsAreOutOfView) {
  cv::rectangle(img_, cv::Rect(10, 10, 1, 2), rgb255(spec_.ball.colour), cv::FILLED);  // 2 px
  seg_.extract(img_, 0, out_);
  for (const world::Features& f : out_.targets) {
    EXPECT_FALSE(f.visible);
    for (double x : f.v) EXPECT_EQ(x, 0.0);
  }
}

TEST_F(SegmentationTest, GoalYellowIsNotTakenForTheBallAndBack) {
  cv::rectangle(img_, cv::Rect(40, 10, 80, 30), rgb255(spec_.goal.colour), cv::FILLED);
  seg_.extract(img_, 0, out_);
  EXPECT_FALSE(out_.targets[0].visible);
  EXPECT_TRUE(out_.targets[1].visible);
  img_.setTo(cv::Scalar(60, 80, 60));
  cv::rectangle(img_, cv::Rect(40, 10, 80, 30), rgb255(spec_.ball.colour), cv::FILLED);
  seg_.extract(img_, 0, out_);
  EXPECT_TRUE(out_.targets[0].visible);
  EXPECT_FALSE(out_.targets[1].visible);
}

TEST(ColourClass, HueOfPrimaryColours) {
  EXPECT_EQ(colour_class({1, 0, 0}).hue, 0);
  EXPECT_EQ(colour_class({0, 1, 0}).hue, 60);
  EXPECT_EQ(colour_class({0, 0, 1}).hue, 120);
  const Palette p = palette_for(testing::two_robot_spec());
  EXPECT_LT(p.ball.hue + p.ball.hue_tol, p.goal.hue - p.goal.hue_tol);  // disjoint
}

}  // namespace
}  // namespace cvarl::vision
