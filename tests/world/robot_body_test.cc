#include "cvarl/world/robot_body.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cvarl::world {
namespace {

BodyBox box(double x, double y, double theta) {
  return {x, y, std::cos(theta), std::sin(theta), 0.2, 0.1};
}

TEST(RobotBody, PenetrationDepthAndNormalOfOverlappingBoxes) {
  const Penetration p = box_penetration(box(0, 0, 0), box(0.35, 0.0, 0));
  ASSERT_TRUE(p.hit);
  EXPECT_NEAR(p.depth, 0.05, 1e-12);
  EXPECT_NEAR(p.nx, 1.0, 1e-12);
  EXPECT_FALSE(box_penetration(box(0, 0, 0), box(0.41, 0.0, 0)).hit);
  // Rotated by 90 degrees the second box is only 0.1 long along x.
  EXPECT_FALSE(box_penetration(box(0, 0, 0), box(0.31, 0.0, M_PI / 2)).hit);
  EXPECT_TRUE(box_penetration(box(0, 0, 0), box(0.29, 0.0, M_PI / 2)).hit);
}

TEST(RobotBody, SegmentThroughBodyIsBlockedAndOverItIsNot) {
  const BodyBox b = box(1.0, 0.0, 0.3);
  const double cam[3] = {0, 0, 0.35};
  const double low[3] = {2.0, 0.0, 0.1};
  const double high[3] = {2.0, 0.0, 1.0};
  const double aside[3] = {2.0, 1.0, 0.1};
  EXPECT_TRUE(segment_hits_body(b, 0.3, cam, low));
  EXPECT_FALSE(segment_hits_body(b, 0.3, cam, high));
  EXPECT_FALSE(segment_hits_body(b, 0.3, cam, aside));
  const double short_end[3] = {0.5, 0.0, 0.1};  // ends before the body
  EXPECT_FALSE(segment_hits_body(b, 0.3, cam, short_end));
}

}  // namespace
}  // namespace cvarl::world
