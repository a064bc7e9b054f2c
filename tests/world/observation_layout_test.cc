// world::lay_out_observation: the one place that orders a robot's targets
// (ball, goal, the other robots by index), used by both cameras and by
// Env's blank view of a blind robot.
#include <gtest/gtest.h>

#include "cvarl/world/types.h"

namespace cvarl::world {
namespace {

TEST(ObservationLayout, BallGoalThenTheOtherRobotsInIndexOrder) {
  EXPECT_EQ(num_targets(1), 2);
  EXPECT_EQ(num_targets(2), 3);
  EXPECT_EQ(num_targets(4), 5);
  Observation o;
  lay_out_observation(2, 4, o);  // robot 2 of 0..3
  ASSERT_EQ(o.targets.size(), 5u);
  EXPECT_EQ(o.targets[0].kind, TargetKind::Ball);
  EXPECT_EQ(o.targets[0].robot, -1);
  EXPECT_EQ(o.targets[1].kind, TargetKind::Goal);
  EXPECT_EQ(o.targets[1].robot, -1);
  const int others[3] = {0, 1, 3};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(o.targets[static_cast<size_t>(2 + k)].kind, TargetKind::Robot);
    EXPECT_EQ(o.targets[static_cast<size_t>(2 + k)].robot, others[k]);
  }
}

TEST(ObservationLayout, LeavesTheFeaturesAsTheyWere) {
  Observation o;
  lay_out_observation(0, 2, o);
  o.targets[2].visible = true;
  o.targets[2].v[0] = 0.25;
  lay_out_observation(0, 2, o);  // every step's cameras lay it out again
  EXPECT_TRUE(o.targets[2].visible);
  EXPECT_EQ(o.targets[2].v[0], 0.25);
  EXPECT_EQ(o.targets[2].robot, 1);
}

}  // namespace
}  // namespace cvarl::world
