// The [schedule] keys of a real choice on a tiny config (shared by the run
// and resume tests): `learners` learners per turn, validated on a few
// trials, the shooter chosen "pooled" after the passer's short second turn,
// and the real world's choice among all of them, `trials` trials each.
#pragma once

#include <toml++/toml.h>

namespace cvarl::testing {

inline void set_real_choice(toml::table& schedule, int learners, int trials) {
  schedule.insert_or_assign("restarts", learners);
  schedule.insert_or_assign("restart_trials", trials);
  schedule.insert_or_assign("passer_again_trials", 6);
  schedule.insert_or_assign("shooter_choice", "pooled");
  schedule.insert_or_assign("real_choice", learners);
  schedule.insert_or_assign("real_choice_trials", trials);
}

}  // namespace cvarl::testing
