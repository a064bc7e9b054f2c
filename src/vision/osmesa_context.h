// OSMesa software context (internal to vision/gl_context.cc).
#pragma once

#include <memory>

#include "cvarl/vision/gl_context.h"

namespace cvarl::vision {

// Throws RunError("OSMesa: ...") when no context can be made.
std::unique_ptr<GlContext> make_osmesa_context();

}  // namespace cvarl::vision
