#include "cvarl/vision/renderer.h"

#include <opencv2/core.hpp>

#include "cvarl/core/error.h"
#include "cvarl/world/mujoco_mjcf.h"

namespace cvarl::vision {

SceneRenderer::SceneRenderer(const world::WorldSpec& spec, const world::RealSpec& real)
    : gl_(GlContext::create(real.gl)),
      model_(world::compile_mjcf(world::field_mjcf(spec, real))),
      data_(mj_makeData(model_.get())),
      index_(world::index_field_model(model_.get(), static_cast<int>(spec.robots.size()))),
      ball_radius_(spec.ball.radius),
      width_(real.render_width),
      height_(real.render_height) {
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  gl_->make_current();
  mjv_makeScene(model_.get(), &scene_, 300);
  mjr_makeContext(model_.get(), &context_, mjFONTSCALE_50);
  if (!context_.offFBO) throw RunError("MuJoCo renderer: no offscreen framebuffer");
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    throw RunError("MuJoCo renderer: cannot select the offscreen framebuffer");
  }
  scene_.flags[mjRND_SHADOW] = 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  scene_.flags[mjRND_SKYBOX] = 0;
  scene_.flags[mjRND_FOG] = 0;
  camera_.type = mjCAMERA_FIXED;
  raw_.resize(static_cast<size_t>(width_) * height_ * 3);
  image_.create(height_, width_, CV_8UC3);
}

SceneRenderer::~SceneRenderer() {
  gl_->make_current();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void SceneRenderer::drop_robot_geoms(int robot) {
  int kept = 0;
  for (int g = 0; g < scene_.ngeom; ++g) {
    const mjvGeom& geom = scene_.geoms[g];
    const bool own =
        geom.objtype == mjOBJ_GEOM && geom.objid >= 0 && index_.geom_robot[geom.objid] == robot;
    if (!own) scene_.geoms[kept++] = geom;
  }
  scene_.ngeom = kept;
}

const cv::Mat& SceneRenderer::render(const world::WorldState& state, int robot) {
  if (robot < 0 || robot >= static_cast<int>(index_.robots.size())) {
    throw RunError("renderer: no robot " + std::to_string(robot));
  }
  gl_->make_current();
  world::place_state(model_.get(), data_.get(), index_, state, ball_radius_);
  camera_.fixedcamid = index_.robots[robot].camera;
  mjv_updateScene(model_.get(), data_.get(), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  // The lens offset (the camera's MJCF user value): an off-axis frustum whose
  // principal point lies lens_offset x width right of the image centre.
  // mjr_render spans the near plane from frustum_center - w/2 to
  // frustum_center + w/2, w = (width/height) (top - bottom).
  if (const double off = index_.robots[robot].lens_offset; off != 0) {
    for (mjvGLCamera& c : scene_.camera) {
      const double w = static_cast<double>(width_) / height_ * (c.frustum_top - c.frustum_bottom);
      c.frustum_center = static_cast<float>(-off * w);
    }
  }
  drop_robot_geoms(robot);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(raw_.data(), nullptr, viewport, &context_);
  // MuJoCo returns rows bottom-up.
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int r = 0; r < height_; ++r) {
    std::copy_n(raw_.data() + (height_ - 1 - r) * row, row, image_.ptr<unsigned char>(r));
  }
  return image_;
}

}  // namespace cvarl::vision
