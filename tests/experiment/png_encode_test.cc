// The camera frames' PNG encoder (src/experiment/png_encode.h): what libpng
// decodes is the image given, row padding skipped.
#include "experiment/png_encode.h"

#include <gtest/gtest.h>
#include <png.h>

#include <string>
#include <vector>

namespace cvarl::experiment {
namespace {

TEST(PngEncode, DecodesToTheSamePixels) {
  const int width = 5, height = 3;
  const std::size_t stride = width * 3 + 7;  // padded rows, as a cv::Mat ROI has
  std::vector<unsigned char> rgb(stride * height, 0xEE);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width * 3; ++x)
      rgb[y * stride + x] = static_cast<unsigned char>(17 * y + 5 * x);
  const std::string png = encode_png_rgb(rgb.data(), width, height, stride);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");

  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_memory(&image, png.data(), png.size()), 0) << image.message;
  EXPECT_EQ(image.width, static_cast<png_uint_32>(width));
  EXPECT_EQ(image.height, static_cast<png_uint_32>(height));
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> back(PNG_IMAGE_SIZE(image));
  ASSERT_NE(png_image_finish_read(&image, nullptr, back.data(), 0, nullptr), 0) << image.message;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width * 3; ++x)
      EXPECT_EQ(back[y * width * 3 + x], rgb[y * stride + x]) << y << " " << x;
}

}  // namespace
}  // namespace cvarl::experiment
