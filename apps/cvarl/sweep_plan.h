// `cvarl sweep`: the plan of a sweep (docs/sweeps.md). Seeds times grid
// points become tasks; each task is one `cvarl run` into its own run
// directory under the sweep directory, with its effective config written
// beside it as task.toml:
//   DIR/seed<S>/                 without --grid
//   DIR/<point>/seed<S>/         with --grid; <point> names its values
// `--set table.key=value` and every `--grid table.key=v1,v2,...` value are
// TOML values applied to the parsed config, and every resulting config is
// checked by the config's own strict reader (experiment/config.h) before
// anything is written: a bad key or value is an InputError (exit 2).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cvarl::app::sweep {

// One `--set table.key=value`, or one value of a `--grid`.
struct Setting {
  std::string key;    // dotted path into the config ("learn.lambda")
  std::string value;  // the value as TOML, as toml++ writes it ("0.5", "'mode'")
  std::string flag;   // what names it in messages ("--set learn.lambda=0.5")
};

struct GridAxis {
  std::string key;
  std::vector<Setting> values;  // in the order given
};

struct Point {
  std::string name;             // its folder; "" without a grid
  std::string label;            // "learn.lambda=0.5, learn.bins=8"; "" without a grid
  std::vector<Setting> values;  // one per grid axis
  std::string config_text;      // the effective config of its tasks (task.toml)
};

struct Task {
  std::size_t point = 0;
  std::uint64_t seed = 0;
  std::string dir;  // relative to the sweep directory
};

// The flags of `cvarl sweep` that make the plan.
struct Request {
  std::string config;
  std::string seeds;
  std::vector<std::string> sets, grids;
  std::vector<std::string> run_flags;  // given to every task's `cvarl run`
};

struct Plan {
  std::string config;
  std::vector<std::uint64_t> seeds;
  std::vector<Setting> sets;
  std::vector<GridAxis> grid;
  std::vector<std::string> run_flags;
  std::vector<Point> points;  // the cartesian product of the grid, first axis outermost
  std::vector<Task> tasks;    // points outermost, then seeds
};

// "1-16", "7" or "1-4,9,12-13": distinct seeds in the order given.
std::vector<std::uint64_t> parse_seeds(const std::string& text);
Setting parse_set(const std::string& arg);
// table.key=v1,v2,...: the values are the elements of a TOML array.
GridAxis parse_grid(const std::string& arg);

// Every config checked, nothing written. InputError (one line) on bad input.
Plan make_plan(const Request& request);

// The file of a task's effective config, inside its run directory.
inline constexpr const char* kTaskConfig = "task.toml";

}  // namespace cvarl::app::sweep
