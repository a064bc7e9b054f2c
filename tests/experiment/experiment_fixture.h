// Shared helpers of the experiment tests: a private temporary directory, the
// default config (configs/paper.toml) as a toml::table to modify in code, and
// a small config that runs the whole protocol in seconds.
#pragma once

#include <toml++/toml.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cvarl/core/progress.h"
#include "cvarl/experiment/config.h"

namespace cvarl::experiment::testing {

namespace fs = std::filesystem;

inline fs::path paper_config_path() {
  return fs::path(CVARL_SOURCE_DIR) / "configs" / "paper.toml";
}

inline toml::table paper_table() { return toml::parse_file(paper_config_path().string()); }

// Replaces (never appends to) the top-level table `name`.
inline void set_table(toml::table& root, const std::string& name, toml::table t) {
  root.insert_or_assign(name, std::move(t));
}

// A config (paper.toml by default) with every learning budget cut to a few
// trials: one learner per turn, no second turn for the passer.
inline toml::table tiny_table_from(const fs::path& config) {
  toml::table root = toml::parse_file(config.string());
  set_table(root, "sysid", toml::table{{"estimate_trials", 8}, {"max_lag", 3}, {"max_order", 4}});
  set_table(root, "schedule",
            toml::table{{"passer_trials", 12},
                        {"shooter_trials", 12},
                        {"curve_window", 4},
                        {"relearn_trials", 2},
                        {"restarts", 1},
                        {"passer_again_trials", 0}});
  set_table(root, "evaluation",
            toml::table{{"sim_trials", 6}, {"real_before_trials", 3}, {"real_after_trials", 2}});
  set_table(root, "baselines", toml::table{{"methods", toml::array{"random"}}});
  return root;
}
inline toml::table tiny_table() { return tiny_table_from(paper_config_path()); }

// tiny_table() with a learning baseline besides the random one (raw
// features), so the baselines' learning phases are checkpointed too, on
// trials of at most 300 steps.
inline toml::table tiny_table_with_learning_baseline() {
  toml::table root = tiny_table();
  root["world"].as_table()->insert_or_assign("step_limit", 300);
  set_table(root, "baselines", toml::table{{"methods", toml::array{"raw", "random"}}});
  return root;
}

// Square corners (no [world.field] corner_fillet). The tests that need a
// seed with some property (a choice kept or changed, a re-learned row
// reached) found their seeds on square corners; the field makes no
// difference to what they test.
inline void square_corners(toml::table& root) {
  toml::table* world = root["world"].as_table();
  if (!world->contains("field")) world->insert_or_assign("field", toml::table{});
  (*world)["field"].as_table()->insert_or_assign("corner_fillet", 0.0);
}

inline std::string to_text(const toml::table& t) {
  std::ostringstream ss;
  ss << t << "\n";
  return ss.str();
}

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() / ("cvarl_experiment_test_" + std::to_string(::getpid()) +
                                         "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return path_ / name;
  }
  fs::path write(const std::string& name, const toml::table& t) const {
    return write(name, to_text(t));
  }

 private:
  fs::path path_;
};

// Progress bars off: the tests' output stays readable.
struct QuietProgress {
  QuietProgress() { Progress::set_quiet(true); }
};

}  // namespace cvarl::experiment::testing
