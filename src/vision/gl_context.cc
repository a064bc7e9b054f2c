#include "cvarl/vision/gl_context.h"

#include <cstdlib>
#include <vector>

#include "cvarl/core/error.h"
#include "vision/egl_context.h"
#include "vision/osmesa_context.h"

namespace cvarl::vision {

world::GlBackend resolve_gl_backend(world::GlBackend requested) {
  const char* env = std::getenv("CVARL_GL");
  if (env && *env) return world::parse_gl_backend(env, "environment variable CVARL_GL");
  return requested;
}

namespace {
// MuJoCo loads its GL function pointers once per process, from the first
// context it sees: every later context must use the same backend.
world::GlBackend g_process_backend = world::GlBackend::Auto;
}  // namespace

std::unique_ptr<GlContext> GlContext::create(world::GlBackend requested) {
  // llvmpipe renders a 160x120 frame faster on the calling thread than
  // split over worker threads (docs/real.md); a user's setting wins.
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  std::unique_ptr<GlContext> ctx =
      create_unpinned(g_process_backend != world::GlBackend::Auto ? g_process_backend
                                                                  : resolve_gl_backend(requested));
  g_process_backend = ctx->backend();
  return ctx;
}

std::unique_ptr<GlContext> GlContext::create_unpinned(world::GlBackend backend) {
  std::string why;
  if (backend == world::GlBackend::Egl || backend == world::GlBackend::Auto) {
    try {
      return make_egl_context();
    } catch (const RunError& e) {
      why = e.what();
      if (backend == world::GlBackend::Egl) throw;
    }
  }
  try {
    return make_osmesa_context();
  } catch (const RunError& e) {
    if (backend == world::GlBackend::OsMesa) throw;
    throw RunError("no headless OpenGL backend could start: " + why + "; " + e.what());
  }
}

}  // namespace cvarl::vision
