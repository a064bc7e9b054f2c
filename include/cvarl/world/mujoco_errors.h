// MuJoCo reports fatal errors through a C callback that by default waits
// for Enter and exits, and warnings by writing MUJOCO_LOG.TXT into the
// working folder. install_mujoco_handlers() makes both one clear line on
// stderr instead ("cvarl: MuJoCo error: ..."), fatal errors exiting with
// code 1 as a failed run (docs/formats.md). Idempotent.
#pragma once

namespace cvarl::world {

void install_mujoco_handlers();

}  // namespace cvarl::world
