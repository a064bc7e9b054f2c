// A headless OpenGL context for MuJoCo's renderer: EGL on Mesa's surfaceless
// platform (no display, no GPU needed; llvmpipe), or OSMesa as a fallback.
// Choice: the CVARL_GL environment variable ("egl", "osmesa" or "auto")
// overrides the requested backend; "auto" tries EGL, then OSMesa.
#pragma once

#include <memory>
#include <string>

#include "cvarl/world/real_spec.h"

namespace cvarl::vision {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes this context current on the calling thread.
  virtual void make_current() = 0;
  virtual world::GlBackend backend() const = 0;

  // Creates a context (current on return). Throws cvarl::RunError naming
  // each backend tried and why it failed, InputError for a bad CVARL_GL.
  // MuJoCo binds its GL functions once per process, so the first backend
  // that starts is kept for every later context of the process.
  static std::unique_ptr<GlContext> create(world::GlBackend requested);

 private:
  static std::unique_ptr<GlContext> create_unpinned(world::GlBackend backend);
};

// The backend `requested` resolves to after the CVARL_GL override.
world::GlBackend resolve_gl_backend(world::GlBackend requested);

}  // namespace cvarl::vision
