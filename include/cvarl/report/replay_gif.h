// Animated replays of sample trials: the top view (every replay) and the
// robots' cameras side by side with the segmentation drawn over (real-world
// trials with frames). Small by design: 320 x 240, every 2nd step, a 32-colour
// palette, only changed rectangles stored.
#pragma once

#include <cstddef>
#include <string>

#include "cvarl/report/run_data.h"

namespace cvarl::report {

struct GifOptions {
  int width = 320, height = 240;  // of the top view
  int every = 2;                  // draw every n-th step (and always the last)
  int delay_cs = 8;               // per frame, hundredths of a second
  int final_delay_cs = 150;       // the last frame holds
  int colours = 32;
};

// Frames a top-view GIF of `steps` steps has: ceil(steps / every), the last
// one showing the final step (at least 1).
std::size_t topview_gif_frames(std::size_t steps, int every);

// GIF bytes of the top view of `r`.
std::string topview_gif(const Replay& r, const GifOptions& options);

// GIF bytes of the camera frames of `trial` (one GIF frame per time, every
// `every`-th time, robots side by side at 160 x 120); empty without frames.
std::string camera_gif(const CameraTrial& trial, const GifOptions& options);

}  // namespace cvarl::report
