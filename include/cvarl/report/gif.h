// Animated GIFs with giflib, built in memory (write the bytes atomically
// afterwards). Frames are cairo image surfaces mapped to a fixed palette of
// at most 256 colours; after the first, each frame stores only the rectangle
// that changed, so replays stay small.
#pragma once

#include <cairo.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cvarl/report/canvas.h"

namespace cvarl::report {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

Rgb8 to_rgb8(const Rgb& c);

// Counts of colours quantised to 5 bits per channel (32768 bins).
using ColourHistogram = std::vector<std::uint32_t>;
ColourHistogram make_histogram();
void add_to_histogram(ColourHistogram& h, cairo_surface_t* image);

// `reserved` first, then median-cut colours of `h` up to `colours` in all
// (a power of two is best; at most 256).
std::vector<Rgb8> median_cut_palette(const ColourHistogram& h, int colours,
                                     const std::vector<Rgb8>& reserved);

class GifEncoder {
 public:
  // Every frame is width x height; `delay_cs` hundredths of a second each;
  // the animation loops forever.
  GifEncoder(int width, int height, std::vector<Rgb8> palette, int delay_cs);
  ~GifEncoder();
  GifEncoder(const GifEncoder&) = delete;
  GifEncoder& operator=(const GifEncoder&) = delete;

  // Appends a frame (an RGB24 or ARGB32 image surface of the GIF's size),
  // shown for `delay_cs` hundredths of a second (< 0: the GIF's default).
  void add_frame(cairo_surface_t* image, int delay_cs = -1);
  // Ends the file and returns its bytes; no frames may follow.
  std::string finish();
  int frames() const { return frames_; }

 private:
  struct Impl;
  Impl* impl_;
  int frames_ = 0;
};

}  // namespace cvarl::report
