// PNG encoding of 8-bit RGB images with libpng's simplified API. OpenCV's
// imgcodecs would do it too, but it loads about 120 shared libraries (GDAL,
// GDCM, Poppler, HDF5, ...) into every cvarl process, which costs about
// 0.1 s of CPU at start-up (docs/sysid.md, "Speed").
#pragma once

#include <cstddef>
#include <string>

namespace cvarl::experiment {

// The PNG file of a width x height RGB image whose rows start `stride`
// bytes apart. Throws RunError when libpng fails.
std::string encode_png_rgb(const unsigned char* rgb, int width, int height, std::size_t stride);

}  // namespace cvarl::experiment
