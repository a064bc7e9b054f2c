// Images from Python: animated GIFs of RGB frames through the report's
// encoder (report/gif.h: a median-cut palette over every frame, each frame
// after the first stored as the rectangle that changed), written atomically.
#include <cairo.h>
#include <pybind11/numpy.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/report/gif.h"

namespace py = pybind11;

namespace cvarl::python {

namespace {

using Frame = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;
using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

// An H x W x 3 RGB array as a cairo RGB24 surface (one 32-bit xRGB word per pixel).
Surface to_surface(const Frame& rgb) {
  const int h = static_cast<int>(rgb.shape(0)), w = static_cast<int>(rgb.shape(1));
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), &cairo_surface_destroy);
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS) {
    throw RunError("save_gif: cannot allocate a frame");
  }
  cairo_surface_flush(s.get());
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  const std::uint8_t* src = rgb.data();
  for (int y = 0; y < h; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x, src += 3) {
      row[x] = (std::uint32_t{src[0]} << 16) | (std::uint32_t{src[1]} << 8) | src[2];
    }
  }
  cairo_surface_mark_dirty(s.get());
  return s;
}

void save_gif(const std::string& path, const std::vector<Frame>& frames, int delay_cs) {
  if (frames.empty()) throw InputError("save_gif: give at least one frame");
  if (delay_cs < 1 || delay_cs > 65535) {
    throw InputError("save_gif: delay_cs must be in [1, 65535] hundredths of a second");
  }
  const auto& first = frames.front();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    if (f.ndim() != 3 || f.shape(2) != 3 || f.shape(0) < 1 || f.shape(1) < 1) {
      throw InputError("save_gif: frame " + std::to_string(k) +
                       ": expected an H x W x 3 array of RGB bytes");
    }
    if (f.shape(0) != first.shape(0) || f.shape(1) != first.shape(1)) {
      throw InputError("save_gif: frame " + std::to_string(k) + " is " +
                       std::to_string(f.shape(0)) + " x " + std::to_string(f.shape(1)) +
                       ", frame 0 " + std::to_string(first.shape(0)) + " x " +
                       std::to_string(first.shape(1)));
    }
  }
  if (first.shape(0) > 4096 || first.shape(1) > 4096) {
    throw InputError("save_gif: frames larger than 4096 x 4096 px");
  }
  std::vector<Surface> surfaces;
  surfaces.reserve(frames.size());
  report::ColourHistogram hist = report::make_histogram();
  for (const Frame& f : frames) {
    surfaces.push_back(to_surface(f));
    report::add_to_histogram(hist, surfaces.back().get());
  }
  report::GifEncoder gif(static_cast<int>(first.shape(1)), static_cast<int>(first.shape(0)),
                         report::median_cut_palette(hist, 256, {}), delay_cs);
  for (const Surface& s : surfaces) gif.add_frame(s.get());
  write_file_atomic(path, gif.finish());
}

}  // namespace

void bind_image(py::module_& m) {
  m.def("save_gif", &save_gif, py::arg("path"), py::arg("frames"), py::arg("delay_cs") = 10,
        "Writes H x W x 3 uint8 RGB frames as an animated GIF that loops, delay_cs "
        "hundredths of a second per frame.");
}

}  // namespace cvarl::python
