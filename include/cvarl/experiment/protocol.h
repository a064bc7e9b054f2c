// The paper's protocol in the computer simulation (DESIGN phases 1-2 and
// the simulation half of 4): estimate (random actions, one CVA model per
// observer-target pair), learn in turn (passer with the shooter standing
// still, then the shooter with the passer frozen), evaluate; and the same
// learning harness and trial budget for each baseline.
#pragma once

#include "cvarl/env/env.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/experiment/identification.h"
#include "cvarl/experiment/simulation.h"
#include "cvarl/experiment/trials.h"

namespace cvarl::experiment {

// Robot `robot`'s reward for one step, split by origin: the goal (a
// shooter's) or the pass (a passer's), and a collision (everyone's).
StepReward split_reward(const world::WorldSpec& spec, int robot, const world::Events& events);

}  // namespace cvarl::experiment
