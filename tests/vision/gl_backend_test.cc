// The GL backend choice: CVARL_GL overrides the config, and EGL and OSMesa
// render byte-identical frames. MuJoCo binds its GL functions once per
// process, so each backend renders in a child run of this test binary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/vision/gl_context.h"
#include "cvarl/vision/renderer.h"
#include "vision/real_fixture.h"

namespace cvarl::vision {
namespace {

TEST(GlBackend, EnvironmentOverridesTheConfig) {
  const char* old = std::getenv("CVARL_GL");
  const std::string saved = old ? old : "";
  setenv("CVARL_GL", "osmesa", 1);
  EXPECT_EQ(resolve_gl_backend(world::GlBackend::Egl), world::GlBackend::OsMesa);
  setenv("CVARL_GL", "bogus", 1);
  EXPECT_THROW(resolve_gl_backend(world::GlBackend::Auto), InputError);
  unsetenv("CVARL_GL");
  EXPECT_EQ(resolve_gl_backend(world::GlBackend::Egl), world::GlBackend::Egl);
  if (old) setenv("CVARL_GL", saved.c_str(), 1);
}

// Child mode: renders one frame with the backend CVARL_GL names and writes
// it to CVARL_RENDER_DUMP. Skipped in a normal run.
TEST(GlBackendChild, DumpFrame) {
  const char* out = std::getenv("CVARL_RENDER_DUMP");
  if (!out) GTEST_SKIP() << "child mode of GlBackend.EglAndOsMesaRenderTheSameFrame";
  SceneRenderer renderer(testing::two_robot_spec(), world::RealSpec{});
  ASSERT_EQ(renderer.backend(), resolve_gl_backend(world::GlBackend::Auto));
  cv::Mat bgr;
  cv::cvtColor(renderer.render(testing::state_with({0, 0, 0}, {1.2, -0.6, 2.5}, 1.0, 0.2), 0), bgr,
               cv::COLOR_RGB2BGR);
  ASSERT_TRUE(cv::imwrite(out, bgr));
}

TEST(GlBackend, EglAndOsMesaRenderTheSameFrame) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  cv::Mat frames[2];
  const char* names[2] = {"egl", "osmesa"};
  for (int k = 0; k < 2; ++k) {
    const std::filesystem::path png =
        dir / ("cvarl_gl_" + std::string(names[k]) + "_" + std::to_string(::getpid()) + ".png");
    const std::string cmd = "CVARL_GL=" + std::string(names[k]) +
                            " CVARL_RENDER_DUMP=" + png.string() + " " + self +
                            " --gtest_filter=GlBackendChild.DumpFrame > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << names[k];
    frames[k] = cv::imread(png.string());
    std::filesystem::remove(png);
    ASSERT_EQ(frames[k].cols, 160) << names[k];
    ASSERT_EQ(frames[k].rows, 120) << names[k];
  }
  EXPECT_EQ(cv::norm(frames[0], frames[1], cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(frames[0], cv::NORM_INF), 100.0);  // not a blank frame
}

}  // namespace
}  // namespace cvarl::vision
