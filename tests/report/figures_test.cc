// Figures: the right size, and ink where the data says it should be.
#include <gtest/gtest.h>

#include <cmath>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/experiment/replay.h"
#include "cvarl/report/camera_strip.h"
#include "cvarl/report/curves_figure.h"
#include "cvarl/report/order_figure.h"
#include "cvarl/report/run_data.h"
#include "cvarl/report/topview.h"
#include "cvarl/world/spec_toml.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

namespace fs = std::filesystem;

struct Colour {
  int r, g, b;
};
Colour colour_at(const testing::Pixels& p, int x, int y) {
  const std::uint32_t v = p.at(x, y);
  return {static_cast<int>(v >> 16 & 255), static_cast<int>(v >> 8 & 255),
          static_cast<int>(v & 255)};
}
bool near(const Colour& c, const Rgb& want, int tol) {
  return std::abs(c.r - static_cast<int>(want.r * 255)) <= tol &&
         std::abs(c.g - static_cast<int>(want.g * 255)) <= tol &&
         std::abs(c.b - static_cast<int>(want.b * 255)) <= tol;
}

TEST(TopView, PathsAreDrawnWhereTheRobotsWent) {
  const Replay r = testing::fixture_sim_replay(40);
  const Figure f = topview_figure(r);
  const auto png = testing::read_png(render_png(f.width, f.height, f.draw));
  ASSERT_EQ(png.width, 640);
  ASSERT_EQ(png.height, 560);
  // The figure puts the field in (10, 40, 620, 420); the passer drove along
  // y = -1 from x = -1.5 to 0.5, so (-0.7, -1) is on its path.
  const TopViewLayout L = topview_layout(r, 10, 40, 620, 420);
  const Colour on_path = colour_at(png, static_cast<int>(std::lround(L.px(-0.7))),
                                   static_cast<int>(std::lround(L.py(-1.0))));
  EXPECT_TRUE(near(on_path, robot_colour(0), 40))
      << on_path.r << "," << on_path.g << "," << on_path.b;
  // Off every path, the field's green.
  const Colour empty = colour_at(png, static_cast<int>(std::lround(L.px(-1.2))),
                                 static_cast<int>(std::lround(L.py(1.0))));
  EXPECT_TRUE(near(empty, {0.80, 0.90, 0.76}, 3)) << empty.r << "," << empty.g << "," << empty.b;
  // The goal box, yellow, just behind x = +2 on the centre line.
  const Colour goal = colour_at(png, static_cast<int>(std::lround(L.px(2.1))),
                                static_cast<int>(std::lround(L.py(0.5))));
  EXPECT_TRUE(near(goal, {0.98, 0.86, 0.25}, 3)) << goal.r << "," << goal.g << "," << goal.b;
}

// Corner fillets: the corners are filled with the wall's
// grey; without them the corner is the field's green.
TEST(TopView, CornerFilletsAreDrawnInTheCorners) {
  Replay r = testing::fixture_sim_replay(40);
  auto corner = [](const Replay& rp) {
    const Figure f = topview_figure(rp);
    const auto png = testing::read_png(render_png(f.width, f.height, f.draw));
    const TopViewLayout L = topview_layout(rp, 10, 40, 620, 420);
    // 0.1 m inside the -x-y corner along both walls: inside a 0.5 m fillet.
    return colour_at(png, static_cast<int>(std::lround(L.px(-1.9))),
                     static_cast<int>(std::lround(L.py(-1.4))));
  };
  const Colour square = corner(r);
  EXPECT_TRUE(near(square, {0.80, 0.90, 0.76}, 3))
      << square.r << "," << square.g << "," << square.b;
  r.corner_fillet = 0.5;
  const Colour filleted = corner(r);
  EXPECT_TRUE(near(filleted, {0.30, 0.30, 0.30}, 3))
      << filleted.r << "," << filleted.g << "," << filleted.b;
}

// The replay writer names the corner fillet (only when there is one), and
// the report reads it back.
TEST(TopView, AWrittenReplayKeepsItsCornerFillet) {
  const auto dir = testing::make_fixture("filleted_replay");
  world::WorldSpec spec = world::default_world_spec();
  for (double c : {0.5, 0.0}) {
    spec.field.corner_fillet = c;
    const auto path = dir / (c > 0 ? "filleted.json" : "square.json");
    experiment::write_replay(path, spec, "sim", {});
    const std::string text = read_text_file(path);
    EXPECT_EQ(text.find("corner_fillet") != std::string::npos, c > 0) << text;
    EXPECT_DOUBLE_EQ(parse_replay(text, path.string(), "r").corner_fillet, c);
  }
}

// A replay's field may name its corner fillet; a bad one is an error.
TEST(TopView, AReplayReadsItsCornerFillet) {
  const std::string base =
      R"({"world": "sim", "goal": {"width": 1.2}, "robots": [], "steps": [], "field": )";
  EXPECT_DOUBLE_EQ(
      parse_replay(base + R"({"length": 4, "width": 3}})", "r.json", "r").corner_fillet, 0.0);
  EXPECT_DOUBLE_EQ(
      parse_replay(base + R"({"length": 4, "width": 3, "corner_fillet": 0.3}})", "r.json", "r")
          .corner_fillet,
      0.3);
  try {
    parse_replay(base + R"({"length": 4, "width": 3, "corner_fillet": 2}})", "r.json", "r");
    ADD_FAILURE() << "a 2 m fillet accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corner_fillet"), std::string::npos) << e.what();
  }
}

TEST(OrderFigure, OnePanelPerPairAndNoneWithoutCandidates) {
  const auto dir = testing::make_fixture("order");
  const auto d = load_run(dir);
  const Figure sim = order_selection_figure(d.results.table1, "simulation", OrderQuantity::kAic);
  EXPECT_EQ(sim.width, 3 * 320);        // five pairs, three columns
  EXPECT_EQ(sim.height, 58 + 2 * 240);  // two rows
  const auto png = testing::read_png(render_png(sim.width, sim.height, sim.draw));
  EXPECT_EQ(png.width, sim.width);
  // The red ring of the chosen order exists somewhere in the first panel.
  int red = 0;
  for (int y = 58; y < 58 + 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      const Colour c = colour_at(png, x, y);
      if (c.r > 180 && c.g < 60 && c.b < 60) ++red;
    }
  }
  EXPECT_GT(red, 20);
  std::vector<Table1Entry> bare = {{"simulation", "a", "b", 1, 1, 0, 0, false, false, {}}};
  EXPECT_EQ(order_selection_figure(bare, "simulation", OrderQuantity::kAic).width, 0);
}

TEST(CurvesFigure, APanelPerMethodAndStage) {
  const auto d = load_run(testing::make_fixture("curves"));
  const Figure f = learning_curves_figure(d.curves);
  EXPECT_EQ(f.width, 2 * 400);
  EXPECT_EQ(f.height, 56 + 2 * 250);  // cva/raw x passer/shooter
  const Figure s = learning_steps_figure(d.curves);
  EXPECT_EQ(s.width, 2 * 400);
  EXPECT_EQ(s.height, 56 + 250);  // one panel per method
  EXPECT_EQ(learning_curves_figure({}).width, 0);
}

TEST(CameraStrip, TheOverlayIsDrawnOverTheImage) {
  const fs::path png = testing::scratch_root() / "camera" / "f.png";
  testing::write_camera_png(png, 0.2, 0.3, 0.8, -0.8, -0.8);
  const CameraFrame frame = testing::fixture_camera_frame(png);
  const std::string bytes =
      render_png(160, 120, [&](cairo_t* cr) { draw_camera_frame(cr, frame, 0, 0, 1.0); });
  const auto p = testing::read_png(bytes);
  ASSERT_EQ(p.width, 160);
  // Ball box [0, 0, 0.25, 0.25]: x from 60 to 100, y from 45 to 75; its left edge is orange.
  bool orange = false;
  for (int x = 59; x <= 61; ++x) {
    const Colour c = colour_at(p, x, 60);
    orange = orange || (c.r > 200 && c.g < 150 && c.b < 90);
  }
  EXPECT_TRUE(orange);
  // Inside the box, away from the centre cross, the picture shows through (blue).
  const Colour inside = colour_at(p, 70, 50);
  EXPECT_TRUE(near(inside, {0.2, 0.3, 0.8}, 3)) << inside.r << "," << inside.g << "," << inside.b;
  // The robot is not seen: the caption band at the bottom says so (dark).
  const Colour band = colour_at(p, 150, 117);
  EXPECT_LT(band.b, 120);
}

TEST(CameraStrip, KeyMomentsIncludeTheEnds) {
  const auto d = load_run(testing::make_fixture("moments"));
  ASSERT_EQ(d.cameras.size(), 1u);
  const Replay* replay = &d.replays[0];
  ASSERT_EQ(replay->name, "real_after_0");
  const auto m = key_moments(d.cameras[0], replay, 4);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m.front(), 0);
  EXPECT_EQ(m.back(), 25);
  const auto robots = camera_robots(d.cameras[0]);
  ASSERT_EQ(robots.size(), 2u);
  EXPECT_EQ(robots[0], "shooter");
  const Figure f = camera_strip_figure(d.cameras[0], replay);
  EXPECT_GT(f.width, 6 * 240);
  const auto p = testing::read_png(render_png(f.width, f.height, f.draw));
  EXPECT_EQ(p.height, f.height);
}

TEST(Svg, FiguresRenderAsSvgToo) {
  const Replay r = testing::fixture_sim_replay(10);
  const Figure f = topview_figure(r);
  const std::string svg = render_svg(f.width, f.height, f.draw);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"640pt\""), std::string::npos) << svg.substr(0, 300);
}

}  // namespace
}  // namespace cvarl::report
