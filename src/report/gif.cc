#include "cvarl/report/gif.h"

#include <fmt/format.h>
#include <gif_lib.h>

#include <algorithm>
#include <cmath>

#include "cvarl/core/error.h"

namespace cvarl::report {

namespace {

int bin_of(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return (r >> 3) << 10 | (g >> 3) << 5 | (b >> 3);
}

Rgb8 bin_colour(int bin) {
  auto expand = [](int v) { return static_cast<std::uint8_t>(v << 3 | v >> 2); };
  return {expand(bin >> 10 & 31), expand(bin >> 5 & 31), expand(bin & 31)};
}

int giflib_write(GifFileType* gif, const GifByteType* data, int length) {
  static_cast<std::string*>(gif->UserData)
      ->append(reinterpret_cast<const char*>(data), static_cast<std::size_t>(length));
  return length;
}

[[noreturn]] void gif_fail(const char* what, int code) {
  throw RunError(fmt::format("giflib: {}: {}", what, GifErrorString(code)));
}

}  // namespace

Rgb8 to_rgb8(const Rgb& c) {
  auto q = [](double v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
  };
  return {q(c.r), q(c.g), q(c.b)};
}

ColourHistogram make_histogram() { return ColourHistogram(32768, 0); }

void add_to_histogram(ColourHistogram& h, cairo_surface_t* image) {
  cairo_surface_flush(image);
  const int w = cairo_image_surface_get_width(image), ht = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  for (int y = 0; y < ht; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t p = row[x];
      ++h[static_cast<std::size_t>(bin_of(p >> 16 & 255, p >> 8 & 255, p & 255))];
    }
  }
}

std::vector<Rgb8> median_cut_palette(const ColourHistogram& h, int colours,
                                     const std::vector<Rgb8>& reserved) {
  std::vector<Rgb8> out = reserved;
  const int want = std::clamp(colours, 1, 256) - static_cast<int>(reserved.size());
  std::vector<int> bins;
  for (int b = 0; b < 32768; ++b) {
    if (h[static_cast<std::size_t>(b)] > 0) bins.push_back(b);
  }
  if (want <= 0 || bins.empty()) return out;
  struct Box {
    std::vector<int> bins;
  };
  auto channel = [](int bin, int c) {
    return c == 0 ? bin >> 10 & 31 : c == 1 ? bin >> 5 & 31 : bin & 31;
  };
  auto widest = [&](const Box& b, int& range) {
    int best = 0;
    range = -1;
    for (int c = 0; c < 3; ++c) {
      int lo = 31, hi = 0;
      for (int bin : b.bins) {
        lo = std::min(lo, channel(bin, c));
        hi = std::max(hi, channel(bin, c));
      }
      if (hi - lo > range) {
        range = hi - lo;
        best = c;
      }
    }
    return best;
  };
  std::vector<Box> boxes = {{bins}};
  while (static_cast<int>(boxes.size()) < want) {
    // Split the box with the most pixels among those that can be split.
    int pick = -1;
    std::uint64_t most = 0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      if (boxes[i].bins.size() < 2) continue;
      std::uint64_t n = 0;
      for (int bin : boxes[i].bins) n += h[static_cast<std::size_t>(bin)];
      if (pick < 0 || n > most) {
        most = n;
        pick = static_cast<int>(i);
      }
    }
    if (pick < 0) break;
    Box& b = boxes[static_cast<std::size_t>(pick)];
    int range = 0;
    const int c = widest(b, range);
    std::sort(b.bins.begin(), b.bins.end(), [&](int x, int y) {
      return channel(x, c) != channel(y, c) ? channel(x, c) < channel(y, c) : x < y;
    });
    // Cut at the pixel-weighted median.
    std::uint64_t total = 0, run = 0;
    for (int bin : b.bins) total += h[static_cast<std::size_t>(bin)];
    std::size_t cut = 1;
    for (std::size_t i = 0; i + 1 < b.bins.size(); ++i) {
      run += h[static_cast<std::size_t>(b.bins[i])];
      cut = i + 1;
      if (run * 2 >= total) break;
    }
    Box upper{std::vector<int>(b.bins.begin() + static_cast<long>(cut), b.bins.end())};
    b.bins.resize(cut);
    boxes.push_back(std::move(upper));
  }
  for (const auto& b : boxes) {
    double r = 0, g = 0, bl = 0, n = 0;
    for (int bin : b.bins) {
      const double w = h[static_cast<std::size_t>(bin)];
      const Rgb8 c = bin_colour(bin);
      r += w * c.r;
      g += w * c.g;
      bl += w * c.b;
      n += w;
    }
    out.push_back({static_cast<std::uint8_t>(std::lround(r / n)),
                   static_cast<std::uint8_t>(std::lround(g / n)),
                   static_cast<std::uint8_t>(std::lround(bl / n))});
  }
  return out;
}

struct GifEncoder::Impl {
  int width, height, delay_cs;
  std::vector<Rgb8> palette;
  std::vector<std::uint8_t> lookup;  // 15-bit colour -> palette index
  std::vector<std::uint8_t> previous, current;
  std::string bytes;
  GifFileType* gif = nullptr;
};

GifEncoder::GifEncoder(int width, int height, std::vector<Rgb8> palette, int delay_cs)
    : impl_(new Impl{width, height, delay_cs, std::move(palette), {}, {}, {}, {}, nullptr}) {
  Impl& m = *impl_;
  if (m.palette.empty() || m.palette.size() > 256) {
    delete impl_;
    throw RunError("GifEncoder: the palette must hold 1 to 256 colours");
  }
  m.lookup.resize(32768);
  for (int bin = 0; bin < 32768; ++bin) {
    const Rgb8 c = bin_colour(bin);
    int best = 0;
    long best_d = -1;
    for (std::size_t i = 0; i < m.palette.size(); ++i) {
      const long dr = c.r - m.palette[i].r, dg = c.g - m.palette[i].g, db = c.b - m.palette[i].b;
      const long d = 3 * dr * dr + 4 * dg * dg + 2 * db * db;
      if (best_d < 0 || d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    m.lookup[static_cast<std::size_t>(bin)] = static_cast<std::uint8_t>(best);
  }
  int error = 0;
  m.gif = EGifOpen(&m.bytes, giflib_write, &error);
  if (m.gif == nullptr) {
    delete impl_;
    gif_fail("open", error);
  }
  int size = 2;
  while (size < static_cast<int>(m.palette.size())) size *= 2;
  std::vector<GifColorType> colours(static_cast<std::size_t>(size), GifColorType{0, 0, 0});
  for (std::size_t i = 0; i < m.palette.size(); ++i) {
    colours[i] = {m.palette[i].r, m.palette[i].g, m.palette[i].b};
  }
  ColorMapObject* map = GifMakeMapObject(size, colours.data());
  EGifSetGifVersion(m.gif, true);
  const int bits = static_cast<int>(std::log2(size));
  if (EGifPutScreenDesc(m.gif, width, height, bits, 0, map) == GIF_ERROR) {
    GifFreeMapObject(map);
    gif_fail("screen descriptor", m.gif->Error);
  }
  GifFreeMapObject(map);
  // Loop forever (NETSCAPE2.0 application extension).
  unsigned char loop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(m.gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(m.gif, 11, "NETSCAPE2.0") == GIF_ERROR ||
      EGifPutExtensionBlock(m.gif, 3, loop) == GIF_ERROR ||
      EGifPutExtensionTrailer(m.gif) == GIF_ERROR) {
    gif_fail("loop extension", m.gif->Error);
  }
}

GifEncoder::~GifEncoder() {
  if (impl_ != nullptr && impl_->gif != nullptr) {
    int error = 0;
    EGifCloseFile(impl_->gif, &error);
  }
  delete impl_;
}

void GifEncoder::add_frame(cairo_surface_t* image, int delay_cs) {
  Impl& m = *impl_;
  if (m.gif == nullptr) throw RunError("GifEncoder: add_frame after finish");
  cairo_surface_flush(image);
  if (cairo_image_surface_get_width(image) != m.width ||
      cairo_image_surface_get_height(image) != m.height) {
    throw RunError("GifEncoder: frame size differs from the GIF's");
  }
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  m.current.resize(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height));
  for (int y = 0; y < m.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < m.width; ++x) {
      const std::uint32_t p = row[x];
      m.current[static_cast<std::size_t>(y * m.width + x)] =
          m.lookup[static_cast<std::size_t>(bin_of(p >> 16 & 255, p >> 8 & 255, p & 255))];
    }
  }
  // The rectangle that changed since the previous frame (all of the first).
  int x0 = 0, y0 = 0, x1 = m.width - 1, y1 = m.height - 1;
  if (!m.previous.empty()) {
    x0 = m.width;
    y0 = m.height;
    x1 = -1;
    y1 = -1;
    for (int y = 0; y < m.height; ++y) {
      for (int x = 0; x < m.width; ++x) {
        const auto i = static_cast<std::size_t>(y * m.width + x);
        if (m.current[i] != m.previous[i]) {
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
        }
      }
    }
    if (x1 < 0) x0 = y0 = x1 = y1 = 0;  // unchanged: one pixel, to keep the timing
  }
  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSE_DO_NOT;
  gcb.UserInputFlag = false;
  gcb.DelayTime = delay_cs < 0 ? m.delay_cs : delay_cs;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType ext[4];
  const std::size_t len = EGifGCBToExtension(&gcb, ext);
  if (EGifPutExtension(m.gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(len), ext) == GIF_ERROR ||
      EGifPutImageDesc(m.gif, x0, y0, x1 - x0 + 1, y1 - y0 + 1, false, nullptr) == GIF_ERROR) {
    gif_fail("frame header", m.gif->Error);
  }
  for (int y = y0; y <= y1; ++y) {
    if (EGifPutLine(m.gif, m.current.data() + static_cast<std::size_t>(y * m.width + x0),
                    x1 - x0 + 1) == GIF_ERROR) {
      gif_fail("frame pixels", m.gif->Error);
    }
  }
  std::swap(m.previous, m.current);
  ++frames_;
}

std::string GifEncoder::finish() {
  Impl& m = *impl_;
  if (m.gif != nullptr) {
    int error = 0;
    if (EGifCloseFile(m.gif, &error) == GIF_ERROR) {
      m.gif = nullptr;
      gif_fail("close", error);
    }
    m.gif = nullptr;
  }
  return m.bytes;
}

}  // namespace cvarl::report
