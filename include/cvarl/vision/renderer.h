// Renders one robot's camera view of a WorldState with MuJoCo's OpenGL
// renderer, headless (vision/gl_context.h). The renderer owns its own copy of
// the field model (world/mujoco_mjcf.h), so it can draw the state of any
// physics, kinematic or MuJoCo. The observing robot itself is not drawn.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "cvarl/vision/gl_context.h"
#include "cvarl/world/mujoco_model.h"
#include "cvarl/world/real_spec.h"
#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::vision {

class SceneRenderer {
 public:
  // Throws RunError if no GL backend starts or the model does not compile.
  SceneRenderer(const world::WorldSpec& spec, const world::RealSpec& real);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Robot `robot`'s camera image of `state`: RGB, 8 bits a channel, the top
  // row first, real.render_width x real.render_height. The reference stays
  // valid until the next call.
  const cv::Mat& render(const world::WorldState& state, int robot);

  world::GlBackend backend() const { return gl_->backend(); }
  int width() const { return width_; }
  int height() const { return height_; }
  const mjModel* model() const { return model_.get(); }

 private:
  void drop_robot_geoms(int robot);

  std::unique_ptr<GlContext> gl_;
  world::MjModelPtr model_;
  world::MjDataPtr data_;
  world::FieldIndex index_;
  double ball_radius_ = 0;
  int width_ = 0, height_ = 0;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<unsigned char> raw_;
  cv::Mat image_;
};

}  // namespace cvarl::vision
