// The JSON codecs of a checkpoint's payloads (docs/formats.md,
// "Checkpoint directory"): trial outcomes and identifications. Each reader
// throws an InputError "<where>: key '<key>': <what>" on one line.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cvarl/experiment/protocol.h"
#include "cvarl/experiment/rollout.h"

namespace cvarl::experiment {

// Trial outcomes as a list of objects, one key per TrialOutcome member
// (docs/formats.md); the reader refuses a missing, unknown or ill-typed key
// and a trial that cannot be (a clean pass without a pass, ...).
nlohmann::json outcomes_to_json(const std::vector<TrialOutcome>& outcomes);
std::vector<TrialOutcome> outcomes_from_json(const nlohmann::json& j, const std::string& where);

// An identification as {rows, models}: Table 1 rows with every candidate
// of the (l, n) scan as objects, and each robot's models as model JSON.
nlohmann::json identification_to_json(const Identification& id);
Identification identification_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace cvarl::experiment
