// OSMesa: Mesa's off-screen software renderer. The context draws into a
// small client buffer; MuJoCo renders into its own framebuffer object.
// libOSMesa is loaded at run time (vision/gl_library.h explains why).
#include "vision/osmesa_context.h"

#include <GL/osmesa.h>

#include <vector>

#include "cvarl/core/error.h"
#include "vision/gl_library.h"

namespace cvarl::vision {
namespace {

constexpr int kBufferSize = 64;  // px; MuJoCo's offscreen FBO is independent of it

struct OsMesaApi {
  using CreateFn = OSMesaContext (*)(GLenum, GLint, GLint, GLint, OSMesaContext);
  using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using DestroyFn = void (*)(OSMesaContext);
  explicit OsMesaApi(const GlLibrary& lib)
      : CreateContextExt(lib.get<CreateFn>("OSMesaCreateContextExt")),
        MakeCurrent(lib.get<MakeCurrentFn>("OSMesaMakeCurrent")),
        DestroyContext(lib.get<DestroyFn>("OSMesaDestroyContext")) {}
  CreateFn CreateContextExt;
  MakeCurrentFn MakeCurrent;
  DestroyFn DestroyContext;
};

const OsMesaApi& osmesa() {
  static const GlLibrary lib("libOSMesa.so.8", "OSMesa", true);
  static const OsMesaApi api(lib);
  return api;
}

class OsMesaContext : public GlContext {
 public:
  OsMesaContext() : buffer_(kBufferSize * kBufferSize * 4) {
    context_ = osmesa().CreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!context_) throw RunError("OSMesa: OSMesaCreateContextExt failed");
    make_current();
  }
  ~OsMesaContext() override { osmesa().DestroyContext(context_); }
  void make_current() override {
    if (!osmesa().MakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSize,
                              kBufferSize)) {
      throw RunError("OSMesa: OSMesaMakeCurrent failed");
    }
  }
  world::GlBackend backend() const override { return world::GlBackend::OsMesa; }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context() { return std::make_unique<OsMesaContext>(); }

}  // namespace cvarl::vision
