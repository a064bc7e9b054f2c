// The CLI tests' small run: configs/paper.toml with the budgets cut to a few
// trials, the protocol's tables replaced (never appended), so the file stays
// valid whatever paper.toml holds.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <vector>

namespace cvarl::testing {

inline toml::table tiny_run_config(const std::vector<std::string>& baselines = {"random"}) {
  toml::table root = toml::parse_file(std::string(CVARL_SOURCE_DIR) + "/configs/paper.toml");
  root.insert_or_assign("sysid",
                        toml::table{{"estimate_trials", 6}, {"max_lag", 3}, {"max_order", 4}});
  root.insert_or_assign("schedule", toml::table{{"passer_trials", 30},
                                                {"shooter_trials", 30},
                                                {"curve_window", 10},
                                                {"relearn_trials", 4},
                                                {"restarts", 1},
                                                {"passer_again_trials", 0}});
  root.insert_or_assign(
      "evaluation",
      toml::table{{"sim_trials", 10}, {"real_before_trials", 4}, {"real_after_trials", 3}});
  toml::array methods;
  for (const auto& m : baselines) methods.push_back(m);
  root.insert_or_assign("baselines", toml::table{{"methods", methods}, {"window", 2}});
  root["world"].as_table()->insert_or_assign("step_limit", 300);
  return root;
}

}  // namespace cvarl::testing
