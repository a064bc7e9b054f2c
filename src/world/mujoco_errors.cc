#include "cvarl/world/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>

namespace cvarl::world {
namespace {

void on_error(const char* msg) {
  std::fprintf(stderr, "cvarl: MuJoCo error: %s\n", msg);
  std::exit(1);
}

void on_warning(const char* msg) { std::fprintf(stderr, "cvarl: MuJoCo warning: %s\n", msg); }

}  // namespace

void install_mujoco_handlers() {
  mju_user_error = on_error;
  mju_user_warning = on_warning;
}

}  // namespace cvarl::world
