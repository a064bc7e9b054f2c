// The paper's protocol in the computer simulation (DESIGN phases 1-2 and
// the simulation half of 4): estimate (random actions, one CVA model per
// observer-target pair), learn in turn (passer with the shooter standing
// still, then the shooter with the passer frozen), evaluate; and the same
// learning harness and trial budget for each baseline. This header gathers
// its parts: identification.h, trials.h and simulation.h.
#pragma once

#include "cvarl/env/env.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/experiment/identification.h"
#include "cvarl/experiment/simulation.h"
#include "cvarl/experiment/trials.h"
