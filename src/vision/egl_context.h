// EGL surfaceless context (internal to vision/gl_context.cc).
#pragma once

#include <memory>

#include "cvarl/vision/gl_context.h"

namespace cvarl::vision {

// Throws RunError("EGL: ...") when the surfaceless platform is unavailable.
std::unique_ptr<GlContext> make_egl_context();

}  // namespace cvarl::vision
