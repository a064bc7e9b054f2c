#include "cvarl/report/gif.h"

#include <gif_lib.h>
#include <gtest/gtest.h>

#include <cstring>

#include "cvarl/report/replay_gif.h"
#include "report/fixture.h"

namespace cvarl::report {
namespace {

struct Decoded {
  int width = 0, height = 0, frames = 0, colours = 0;
  bool ok = false;
};

Decoded decode(const std::string& bytes) {
  struct Reader {
    const std::string* s;
    std::size_t pos;
  } reader{&bytes, 0};
  auto read_fn = [](GifFileType* gif, GifByteType* out, int n) -> int {
    auto* r = static_cast<Reader*>(gif->UserData);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(n), r->s->size() - r->pos);
    std::memcpy(out, r->s->data() + r->pos, k);
    r->pos += k;
    return static_cast<int>(k);
  };
  int error = 0;
  GifFileType* gif = DGifOpen(&reader, read_fn, &error);
  Decoded d;
  if (gif == nullptr) return d;
  d.ok = DGifSlurp(gif) == GIF_OK;
  d.width = gif->SWidth;
  d.height = gif->SHeight;
  d.frames = gif->ImageCount;
  d.colours = gif->SColorMap ? gif->SColorMap->ColorCount : 0;
  DGifCloseFile(gif, &error);
  return d;
}

TEST(TopViewGif, OneFramePerSecondStepOfTheTrial) {
  GifOptions o;
  const Decoded even = decode(topview_gif(testing::fixture_sim_replay(40), o));
  ASSERT_TRUE(even.ok);
  EXPECT_EQ(even.width, 320);
  EXPECT_EQ(even.height, 240);
  EXPECT_EQ(even.frames, 20);
  EXPECT_LE(even.colours, 32);
  const Decoded odd = decode(topview_gif(testing::fixture_sim_replay(41), o));
  EXPECT_EQ(odd.frames, 21);
  EXPECT_EQ(topview_gif_frames(41, 2), 21u);
  EXPECT_EQ(topview_gif_frames(0, 2), 1u);
}

TEST(TopViewGif, StaysSmall) {
  const std::string bytes = topview_gif(testing::fixture_sim_replay(200), GifOptions{});
  EXPECT_EQ(decode(bytes).frames, 100);
  EXPECT_LT(bytes.size(), 200u * 1024u);  // changed rectangles only
}

TEST(CameraGif, FramesAtEverySecondTimeAndTheLast) {
  const auto d = load_run(testing::make_fixture("camera_gif"));
  ASSERT_EQ(d.cameras.size(), 1u);
  const Decoded g = decode(camera_gif(d.cameras[0], GifOptions{}));
  ASSERT_TRUE(g.ok);
  EXPECT_EQ(g.width, 320);   // two robots side by side
  EXPECT_EQ(g.height, 136);  // 120 + the label band
  EXPECT_EQ(g.frames, 4);    // t = 0, 10, 20 and the last, 25
  EXPECT_LE(g.colours, 32);
  EXPECT_TRUE(camera_gif(CameraTrial{}, GifOptions{}).empty());
}

TEST(MedianCut, KeepsReservedColoursAndTheBudget) {
  ColourHistogram h = make_histogram();
  for (int i = 0; i < 32768; i += 7) h[static_cast<std::size_t>(i)] = 1 + i % 5;
  const auto p = median_cut_palette(h, 16, {{1, 2, 3}});
  ASSERT_EQ(p.size(), 16u);
  EXPECT_EQ(p[0].r, 1);
  EXPECT_EQ(p[0].b, 3);
}

}  // namespace
}  // namespace cvarl::report
