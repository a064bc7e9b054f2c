// A small run directory written by the tests themselves, in the layout
// `cvarl run` writes (docs/report.md), with known numbers to assert on.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cvarl/report/run_data.h"

namespace cvarl::report::testing {

struct FixtureOptions {
  bool real = true;    // table1 real rows, table2, evaluation.real, real replay
  bool frames = true;  // frames/real_after_0 (needs real)
  int sim_steps = 40;  // steps of replays/sim_eval_0.json
};

// One batch of results.json with every key: the counts given, the rest 0,
// the endings `shoot` goals and the other trials without a pass.
nlohmann::json batch_json(int trials, int shoot, int pass, int clean, int coll, double steps);
// The smallest results.json that parse_results reads: format,
// schema_version, seed 1, no Table 1 rows, evaluation.sim and comparison.cva.
nlohmann::json minimal_results_json();
// minimal_results_json() with the top-level keys of the JSON object `extra`
// added (or replaced), as text.
std::string results_with(const std::string& extra);

// <tmp>/cvarl_report_tests_<pid>: every test's own folder lives below it, so
// concurrent test processes (other build trees) never share files.
std::filesystem::path scratch_root();

// Creates (or empties) scratch_root()/<name>/<leaf> and writes the fixture
// into it; returns the run directory.
std::filesystem::path make_fixture(const std::string& name, const FixtureOptions& options = {},
                                   const std::string& leaf = "run");

// The fixture's replays, also as parsed data (for figure tests).
Replay fixture_sim_replay(int steps);
CameraFrame fixture_camera_frame(const std::filesystem::path& png);

// Writes a 160 x 120 PNG: a uniform (r, g, b) picture with an orange disc at
// the normalised image point (bx, by).
void write_camera_png(const std::filesystem::path& path, double r, double g, double b, double bx,
                      double by);

// Reads a PNG file into an image surface's pixels; returns false if unreadable.
struct Pixels {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;
  std::uint32_t at(int x, int y) const { return argb[static_cast<std::size_t>(y * width + x)]; }
};
Pixels read_png(const std::string& bytes);

}  // namespace cvarl::report::testing
