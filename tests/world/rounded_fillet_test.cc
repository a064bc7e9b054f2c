// [world.field] corner_segments: a fillet made of chords of the quarter
// circle of radius corner_fillet tangent to both walls. The faces' geometry,
// the outline the top view draws, the MJCF's plates, the config's bound,
// and in both physics a ball and a robot that stay on the field's side of
// every face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/world/corner_fillets.h"
#include "cvarl/world/kinematic_physics.h"
#include "cvarl/world/mujoco_mjcf.h"
#include "cvarl/world/mujoco_physics.h"
#include "cvarl/world/spec_toml.h"
#include "vision/real_fixture.h"

namespace cvarl::world {
namespace {

using testing::state_with;
using testing::two_robot_spec;

WorldSpec rounded(WorldSpec spec, int segments) {
  spec.field.corner_fillet = 0.5;
  spec.field.corner_segments = segments;
  return spec;
}

// A face's two ends: its centre plus and minus half_length along the line.
std::array<std::array<double, 2>, 2> ends(const CornerFillet& f) {
  return {{{f.mx - f.uy * f.half_length, f.my + f.ux * f.half_length},
           {f.mx + f.uy * f.half_length, f.my - f.ux * f.half_length}}};
}

double distance(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

TEST(RoundedFillet, TheFacesAreChordsOfTheQuarterCircleAndTheOutlineJoinsThem) {
  for (int k : {2, 3, 5}) {
    const FieldSpec field = rounded(default_world_spec(), k).field;
    const double c = field.corner_fillet, hl = 0.5 * field.length, hw = 0.5 * field.width;
    const auto faces = corner_fillets(field);
    ASSERT_EQ(faces.size(), static_cast<size_t>(4 * k));
    for (const CornerFillet& f : faces) {
      const double ox = f.sx * (hl - c), oy = f.sy * (hw - c);  // the arc's centre
      for (const auto& e : ends(f)) {
        EXPECT_NEAR(std::hypot(e[0] - ox, e[1] - oy), c, 1e-12) << "k " << k;
        EXPECT_NEAR(f.ux * e[0] + f.uy * e[1], f.limit, 1e-12) << "an end off the face's line";
      }
      // The normal points into the corner.
      EXPECT_GT(f.sx * f.ux, 0);
      EXPECT_GT(f.sy * f.uy, 0);
      // Every vertex of the outline is on the field's side of every face.
      const auto outline = fillet_outline(field.length, field.width, c, k, f.sx, f.sy);
      ASSERT_EQ(outline.size(), static_cast<size_t>(k + 1));
      for (const auto& v : outline) EXPECT_LE(f.ux * v[0] + f.uy * v[1], f.limit + 1e-12);
      // The face's ends are two consecutive outline vertices: segment 0 at
      // the end wall, the outline starting at the side wall.
      const auto e = ends(f);
      const auto& a = outline[static_cast<size_t>(k - f.segment)];
      const auto& b = outline[static_cast<size_t>(k - 1 - f.segment)];
      EXPECT_NEAR(
          std::min(distance(e[0], a) + distance(e[1], b), distance(e[0], b) + distance(e[1], a)),
          0.0, 1e-12)
          << "k " << k << " segment " << f.segment;
    }
    // The outline runs from the side wall's point to the end wall's point.
    const auto pp = fillet_outline(field.length, field.width, c, k, 1, 1);
    EXPECT_DOUBLE_EQ(pp.front()[0], hl - c);
    EXPECT_DOUBLE_EQ(pp.front()[1], hw);
    EXPECT_DOUBLE_EQ(pp.back()[0], hl);
    EXPECT_DOUBLE_EQ(pp.back()[1], hw - c);
  }
}

TEST(RoundedFillet, OneSegmentIsThe45DegreeWall) {
  const FieldSpec field = rounded(default_world_spec(), 1).field;
  const auto faces = corner_fillets(field);
  ASSERT_EQ(faces.size(), 4u);
  for (const CornerFillet& f : faces) {
    EXPECT_DOUBLE_EQ(std::abs(f.ux), 1 / std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(std::abs(f.uy), 1 / std::sqrt(2.0));
    EXPECT_NEAR(f.half_length, 0.5 * 0.5 * std::sqrt(2.0), 1e-15);
  }
  EXPECT_EQ(fillet_outline(field.length, field.width, 0.5, 1, -1, 1).size(), 2u);
}

struct CornerRoll {
  double deepest = -1e9;  // the ball's furthest reach past any face, m
  double nearest = 1e9;   // its centre's nearest approach to the corner point, m
  double speed_out = 0;   // its fastest speed away from the corner, m/s
};

// The ball rolls at the +x+y corner along the diagonal at 1.5 m/s for 30
// periods, the robots parked far away.
template <class Physics>
CornerRoll roll_at_corner(Physics& p, const WorldSpec& spec) {
  const double hx = 0.5 * spec.field.length, hy = 0.5 * spec.field.width;
  WorldState s = state_with({-1.5, -1.0, 0}, {-1.5, 0.0, 0}, hx - 0.9, hy - 0.9);
  s.ball.vx = s.ball.vy = 1.5 / std::sqrt(2.0);
  p.reset(s, 1);
  const Action stop[2] = {};
  const auto faces = corner_fillets(spec.field);
  CornerRoll r;
  for (int t = 0; t < 30; ++t) {
    p.step(stop);
    const BallState& b = p.state().ball;
    for (const CornerFillet& f : faces)
      r.deepest = std::max(r.deepest, fillet_depth(f, b.x, b.y, spec.ball.radius));
    r.nearest = std::min(r.nearest, std::hypot(hx - b.x, hy - b.y));
    r.speed_out = std::max(r.speed_out, -(b.vx + b.vy) / std::sqrt(2.0));
  }
  return r;
}

// Along the diagonal the one 45-degree wall lies c / sqrt(2) = 0.354 m from
// the corner point, the middle of three chords 0.707 - 0.5 cos(15 deg) =
// 0.224 m: the rounded fillet lets the ball 0.13 m nearer the corner.
TEST(RoundedFillet, ABallRollingIntoTheCornerStaysInsideEveryFaceInBothPhysics) {
  const WorldSpec kin = rounded(default_world_spec(), 3);
  KinematicPhysics k(kin);
  const CornerRoll kr = roll_at_corner(k, kin);
  EXPECT_LE(kr.deepest, 1e-9);
  EXPECT_GT(kr.speed_out, 0.3) << "it did not come back out of the corner";
  const WorldSpec kin1 = rounded(default_world_spec(), 1);
  KinematicPhysics k1(kin1);
  EXPECT_NEAR(roll_at_corner(k1, kin1).nearest - kr.nearest, 0.13, 0.01);

  const WorldSpec mj = rounded(two_robot_spec(), 3);
  MujocoPhysics m(mj, RealSpec{});
  const CornerRoll mr = roll_at_corner(m, mj);
  EXPECT_LE(mr.deepest, 0.01);  // soft contacts: a few millimetres into a plate
  EXPECT_GT(mr.speed_out, 0.3) << "it did not come back out of the corner";
  const WorldSpec mj1 = rounded(two_robot_spec(), 1);
  MujocoPhysics m1(mj1, RealSpec{});
  EXPECT_NEAR(roll_at_corner(m1, mj1).nearest - mr.nearest, 0.13, 0.02);
}

TEST(RoundedFillet, ARobotDrivingIntoTheCornerStopsAtTheFaces) {
  for (int k : {1, 4}) {
    const WorldSpec spec = rounded(default_world_spec(), k);
    KinematicPhysics p(spec);
    const double hx = 0.5 * spec.field.length, hy = 0.5 * spec.field.width;
    p.reset(state_with({hx - 1.2, hy - 1.2, M_PI / 4}, {-1.5, -1.0, 0}, -1.0, 0.0), 1);
    const Action a[2] = {{1, 0}, {0, 0}};
    const auto faces = corner_fillets(spec.field);
    double deepest = -1e9;
    for (int t = 0; t < 40; ++t) {
      p.step(a);
      const BodyBox b = body_box(spec.robots[0], p.state().robots[0].pose);
      for (const CornerFillet& f : faces) deepest = std::max(deepest, fillet_depth(f, b));
    }
    EXPECT_LE(deepest, 1e-9) << "k " << k;
    EXPECT_GT(deepest, -0.01) << "it never reached a face, k " << k;
    EXPECT_TRUE(p.state().contacts.robots_at_wall & 1u) << "k " << k;
  }
}

TEST(RoundedFillet, TheMjcfHasAPlatePerFace) {
  const std::string xml = field_mjcf(rounded(two_robot_spec(), 3), RealSpec{});
  int n = 0;
  for (size_t at = xml.find("name=\"wall_fillet_"); at != std::string::npos;
       at = xml.find("name=\"wall_fillet_", at + 1))
    ++n;
  EXPECT_EQ(n, 12);
  EXPECT_NE(xml.find("name=\"wall_fillet_pxpy_2\""), std::string::npos);
  EXPECT_EQ(xml.find("name=\"wall_fillet_pxpy\""), std::string::npos);
}

TEST(RoundedFillet, AConfigSegmentCountOutOfRangeIsRejected) {
  auto from_text = [](const std::string& text) {
    return world_spec_from_toml(toml::parse(std::string_view(text), std::string_view("x.toml")),
                                "x.toml");
  };
  EXPECT_EQ(from_text("[world.field]\ncorner_fillet = 0.5\n").field.corner_segments, 1);
  EXPECT_EQ(from_text("[world.field]\ncorner_segments = 16\n").field.corner_segments, 16);
  for (const char* v : {"0", "17", "2.5"}) {
    try {
      from_text(std::string("[world.field]\ncorner_segments = ") + v + "\n");
      ADD_FAILURE() << v << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("field.corner_segments"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace cvarl::world
