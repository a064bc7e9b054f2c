#include "png_encode.h"

#include <png.h>

#include <string>

#include "cvarl/core/error.h"

namespace cvarl::experiment {

std::string encode_png_rgb(const unsigned char* rgb, int width, int height, std::size_t stride) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  const auto row_stride = static_cast<png_int_32>(stride);
  png_alloc_size_t size = 0;
  // First the size, then the bytes.
  if (png_image_write_to_memory(&image, nullptr, &size, 0, rgb, row_stride, nullptr) == 0) {
    throw RunError(std::string("PNG encoding failed: ") + image.message);
  }
  std::string png(size, '\0');
  if (png_image_write_to_memory(&image, png.data(), &size, 0, rgb, row_stride, nullptr) == 0) {
    throw RunError(std::string("PNG encoding failed: ") + image.message);
  }
  png.resize(size);
  return png;
}

}  // namespace cvarl::experiment
