#include "report/fixture.h"

#include <cairo.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cvarl/experiment/results.h"

namespace cvarl::report::testing {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void write(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

json endings(int goal, int out, int escaped, int no_pass, int untouched, int touched) {
  return {{"goal", goal},
          {"ball_out", out},
          {"ball_escaped", escaped},
          {"no_pass", no_pass},
          {"untouched_after_pass", untouched},
          {"touched_no_goal", touched}};
}

}  // namespace

json batch_json(int trials, int shoot, int pass, int clean, int coll, double steps) {
  return {{"trials", trials},
          {"shoot_success", shoot},
          {"pass_success", pass},
          {"clean_pass", clean},
          {"collisions", coll},
          {"avg_steps", steps},
          {"endings", endings(shoot, 0, 0, trials - shoot, 0, 0)},
          {"shooter_still", 0},
          {"shooter_wall_steps", 0},
          {"collisions_after_pass", 0},
          {"ball_wall_steps", 0},
          {"ball_corner_steps", 0}};
}

json minimal_results_json() {
  return {{"format", "cvarl.results"},
          {"schema_version", cvarl::experiment::kResultsSchemaVersion},
          {"seed", 1},
          {"table1", json::array()},
          {"evaluation", {{"sim", batch_json(2, 1, 1, 0, 0, 10)}}},
          {"comparison", {{"cva", batch_json(2, 1, 1, 0, 0, 10)}}}};
}

std::string results_with(const std::string& extra) {
  json r = minimal_results_json();
  const json add = json::parse(extra);
  for (const auto& [k, v] : add.items()) r[k] = v;
  return r.dump();
}

namespace {

json metrics(int trials, int shoot, int pass, int coll, double steps) {
  return batch_json(trials, shoot, pass, pass / 2, coll, steps);
}

// A Table 1 row with a scan over l = 1..3, n = 1..6 whose AIC is least at (l, n).
json table1_row(const std::string& phase, const std::string& obs, const std::string& target, int l,
                int n, double logr, double aic) {
  json cands = json::array();
  for (int cl = 1; cl <= 3; ++cl) {
    for (int cn = 1; cn <= 6; ++cn) {
      const double a = aic + 6.0 * (cn - n) * (cn - n) + 15.0 * std::abs(cl - l);
      const double r = logr + 0.8 / cn - 0.8 / n + 0.1 * std::abs(cl - l);
      cands.push_back({{"l", cl}, {"n", cn}, {"log_det_R", r}, {"aic", a}});
    }
  }
  return {{"phase", phase}, {"observer", obs},   {"target", target}, {"l", l},
          {"n", n},         {"log_det_R", logr}, {"aic", aic},       {"candidates", cands},
          {"lag_at_cap", false}, {"order_at_cap", false}};
}

json replay_json(const std::string& world, int steps) {
  json j = {{"world", world},
            {"field", {{"length", 4}, {"width", 3}}},
            {"goal", {{"width", 1.2}}},
            {"ball_radius", 0.11},
            {"robots",
             json::array(
                 {{{"name", "passer"}, {"role", "passer"}, {"length", 0.45}, {"width", 0.35}},
                  {{"name", "shooter"}, {"role", "shooter"}, {"length", 0.45}, {"width", 0.35}}})}};
  json st = json::array();
  for (int t = 0; t < steps; ++t) {
    const double u = steps > 1 ? static_cast<double>(t) / (steps - 1) : 0.0;
    // Passer drives straight along y = -1 from x = -1.5 to x = 0.5; the
    // shooter stays near (0.8, 0.4); the ball goes to the shooter, then the goal.
    const json passer = {-1.5 + 2.0 * u, -1.0, 0.0};
    const json shooter = {0.8 + 0.2 * u, 0.4, -0.3};
    json ball = u < 0.5 ? json{-1.0 + 3.6 * u, -0.8 + 2.4 * u}
                        : json{0.8 + 2.4 * (u - 0.5), 0.4 - 0.6 * (u - 0.5)};
    json events = json::array();
    if (t == steps / 4) events.push_back("collision");
    if (t == steps / 2) events.push_back("pass");
    if (t == steps - 1) events.push_back("goal");
    st.push_back({{"t", t}, {"robots", {passer, shooter}}, {"ball", ball}, {"events", events}});
  }
  j["steps"] = st;
  return j;
}

}  // namespace

fs::path scratch_root() {
  return fs::temp_directory_path() / ("cvarl_report_tests_" + std::to_string(::getpid()));
}

namespace {
// Removes scratch_root() when the test program ends, unless
// CVARL_KEEP_TEST_OUTPUT is set (to look at the reports the tests wrote).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::getenv("CVARL_KEEP_TEST_OUTPUT") != nullptr) return;
    std::error_code ec;
    fs::remove_all(scratch_root(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);
}  // namespace

void write_camera_png(const fs::path& path, double r, double g, double b, double bx, double by) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 160, 120);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, r, g, b);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 1.0, 0.55, 0.0);
  cairo_arc(cr, (bx + 1) * 80, (by + 1) * 60, 8, 0, 2 * M_PI);
  cairo_fill(cr);
  cairo_destroy(cr);
  fs::create_directories(path.parent_path());
  cairo_surface_write_to_png(s, path.c_str());
  cairo_surface_destroy(s);
}

Replay fixture_sim_replay(int steps) {
  return parse_replay(replay_json("sim", steps).dump(), "fixture", "sim_eval_0");
}

CameraFrame fixture_camera_frame(const fs::path& png) {
  CameraFrame f;
  f.t = 0;
  f.robot = "shooter";
  f.image = png;
  f.targets = {{"ball", true, {0.0, 0.0, 0.25, 0.25}},
               {"goal", true, {-0.5, -0.4, 0.5, -0.4, 0.5, 0.2, -0.5, 0.2, 0.0, -0.1, 0.3}},
               {"robot", false, {0, 0, 0, 0, 0}}};
  return f;
}

fs::path make_fixture(const std::string& name, const FixtureOptions& o, const std::string& leaf) {
  const fs::path dir = scratch_root() / name / leaf;
  fs::remove_all(dir);
  fs::create_directories(dir);

  json results = {{"format", "cvarl.results"}, {"schema_version", cvarl::experiment::kResultsSchemaVersion}, {"seed", 7}};
  json t1 = json::array({table1_row("simulation", "shooter", "ball", 2, 4, 0.31, 140),
                         table1_row("simulation", "shooter", "goal", 1, 2, -0.05, 118),
                         table1_row("simulation", "shooter", "passer", 3, 5, 1.10, 205),
                         table1_row("simulation", "passer", "ball", 2, 4, 0.70, 150),
                         table1_row("simulation", "passer", "shooter", 3, 5, 0.90, 190)});
  if (o.real) {
    t1.push_back(table1_row("real", "shooter", "ball", 3, 4, 1.50, 260));
    t1.push_back(table1_row("real", "shooter", "goal", 1, 3, -1.20, -700));
    t1.push_back(table1_row("real", "passer", "ball", 3, 4, 1.30, 180));
  }
  results["table1"] = t1;
  results["evaluation"]["sim"] = metrics(100, 61, 44, 12, 402.5);
  if (o.real) {
    results["evaluation"]["real"] = metrics(50, 30, 21, 7, 470.0);
    results["table2"] = {{"before", metrics(100, 40, 28, 30, 590.25)},
                         {"after", metrics(50, 30, 21, 7, 470.0)},
                         {"transfer", "keep"}};
  }
  // How the trials ended, and where; clean passes: half the passes (rounded
  // down) unless set here.
  results["evaluation"]["sim"]["endings"] = endings(61, 9, 0, 20, 4, 6);
  if (o.real) {
    results["table2"]["before"]["endings"] = endings(40, 11, 3, 30, 9, 7);
    results["table2"]["before"]["clean_pass"] = 12;
    results["table2"]["after"]["endings"] = endings(30, 4, 2, 7, 5, 2);
    results["table2"]["after"]["clean_pass"] = 9;
    results["table2"]["after"]["shooter_still"] = 6;
    results["table2"]["after"]["shooter_wall_steps"] = 1000;  // 4 % of 50 x 470
    results["table2"]["after"]["collisions_after_pass"] = 3;
    results["table2"]["after"]["ball_wall_steps"] = 11750;   // 50 %
    results["table2"]["after"]["ball_corner_steps"] = 2350;  // 10 %
  }
  results["comparison"] = {{"cva", metrics(100, 61, 44, 12, 402.5)},
                           {"raw", metrics(100, 35, 30, 20, 520.0)},
                           {"random", metrics(100, 3, 5, 25, 900.0)}};
  results["swap"] = {{"shooter_with_passer_models", {{"log_det_R", 4.5}, {"trials", 20}}},
                     {"passer_with_shooter_models", {{"log_det_R", 3.9}, {"trials", 20}}}};
  results["paper"] = {
      {"table2",
       {{"before", metrics(100, 57, 30, 25, 563)}, {"after", metrics(50, 32, 22, 6, 483)}}}};
  write(dir / "results.json", results.dump(2) + "\n");

  std::string csv = "phase,metric,window_index,trial_end,value\n";
  for (const std::string phase : {"cva:passer", "cva:shooter", "raw:passer", "raw:shooter"}) {
    for (const std::string metric : {"pass_success", "shoot_success", "collision", "avg_steps"}) {
      for (int i = 0; i < 10; ++i) {
        double v = metric == "avg_steps"
                       ? 800.0 - 40.0 * i
                       : (metric == "collision" ? 0.3 - 0.02 * i : 0.05 + 0.07 * i);
        csv += fmt::format("{},{},{},{},{:.6f}\n", phase, metric, i, (i + 1) * 50, v);
      }
    }
  }
  write(dir / "curves.csv", csv);
  write(dir / "config.toml", "[experiment]\nseed = 7\ntrials = 100\n");
  write(dir / "provenance.json", json{{"git_commit", "0123abc"},
                                      {"cvarl_version", "0.1.0"},
                                      {"seed", 7},
                                      {"config", "configs/paper.toml"},
                                      {"machine", "Linux test x86_64"},
                                      {"wall_times", {{"simulation_s", 1.5}}}}
                                     .dump(2));
  write(dir / "replays" / "sim_eval_0.json", replay_json("sim", o.sim_steps).dump());
  if (o.real) {
    write(dir / "replays" / "real_after_0.json", replay_json("real", 30).dump());
    if (o.frames) {
      json index = json::array();
      for (int t = 0; t < 30; t += 5) {
        for (const std::string robot : {"shooter", "passer"}) {
          const std::string image = fmt::format("{}_{:04d}.png", robot, t);
          const double bx = -0.6 + 0.04 * t, by = 0.2;
          write_camera_png(dir / "frames" / "real_after_0" / image, 0.35, 0.6, 0.3, bx, by);
          json targets = json::array();
          targets.push_back(
              {{"kind", "ball"}, {"visible", true}, {"features", {bx, by, 0.1, 0.13}}});
          targets.push_back(
              {{"kind", "goal"},
               {"visible", robot == "shooter"},
               {"features", {-0.4, -0.5, 0.4, -0.5, 0.4, 0.1, -0.4, 0.1, 0.0, -0.2, 0.24}}});
          targets.push_back(
              {{"kind", "robot"}, {"visible", t > 10}, {"features", {0.5, 0.0, 0.3, 0.4, 0.5}}});
          index.push_back({{"t", t}, {"robot", robot}, {"image", image}, {"targets", targets}});
        }
      }
      write(dir / "frames" / "real_after_0" / "index.json", index.dump(1));
    }
  }
  return dir;
}

Pixels read_png(const std::string& bytes) {
  struct Reader {
    const std::string* s;
    std::size_t pos = 0;
  } reader{&bytes};
  auto read_fn = [](void* closure, unsigned char* data, unsigned int length) -> cairo_status_t {
    auto* r = static_cast<Reader*>(closure);
    if (r->pos + length > r->s->size()) return CAIRO_STATUS_READ_ERROR;
    std::copy_n(r->s->data() + r->pos, length, data);
    r->pos += length;
    return CAIRO_STATUS_SUCCESS;
  };
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read_fn, &reader);
  Pixels p;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    p.width = cairo_image_surface_get_width(s);
    p.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < p.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
      p.argb.insert(p.argb.end(), row, row + p.width);
    }
  }
  cairo_surface_destroy(s);
  return p;
}

}  // namespace cvarl::report::testing
