// Camera frames of a recorded real-world trial for the report's camera
// strips (paper Fig. 7(b)): each robot's view re-rendered at a few moments
// of the trial, with the features the segmentation found
// (frames/<name>/index.json + PNGs, docs/report.md).
#pragma once

#include <filesystem>

#include "cvarl/experiment/config.h"
#include "cvarl/experiment/rollout.h"

namespace cvarl::experiment {

// Writes at most `count` evenly spaced moments of `trial` (first and last
// included) for every robot into `dir`.
void write_frames(const std::filesystem::path& dir, const ExperimentConfig& cfg,
                  const TrialRecord& trial, int count);

}  // namespace cvarl::experiment
