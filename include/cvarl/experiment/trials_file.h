// The binary trials file of a checkpoint (records/*.bin; layout in
// docs/formats.md, "Checkpoint directory"): recorded trials, bit-exact, as
// little-endian bytes behind the magic CVTRIALS and a u32 version.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cvarl/experiment/rollout.h"

namespace cvarl::experiment {

// Rises whenever the file's fields change; decode_trials refuses every other.
inline constexpr std::uint32_t kTrialsVersion = 3;

// Trials [from, to) of `trials` as the file's bytes.
std::string encode_trials(const std::vector<TrialRecord>& trials, size_t from, size_t to);
// Appends the file's trials to `out`. InputError naming `where` when the
// bytes are truncated, trail, or are not a trials file of kTrialsVersion.
void decode_trials(std::string_view bytes, const std::string& where, std::vector<TrialRecord>& out);

}  // namespace cvarl::experiment
