// EGL on Mesa's surfaceless platform: no window system and no surface at
// all; MuJoCo renders into its own offscreen framebuffer object. libEGL is
// loaded at run time (vision/gl_library.h explains why).
#include "vision/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <sstream>
#include <string>

#include "cvarl/core/error.h"
#include "vision/gl_library.h"

namespace cvarl::vision {
namespace {

struct EglApi {
  explicit EglApi(const GlLibrary& lib)
      : GetProcAddress(lib.get<PFNEGLGETPROCADDRESSPROC>("eglGetProcAddress")),
        GetError(lib.get<PFNEGLGETERRORPROC>("eglGetError")),
        Initialize(lib.get<PFNEGLINITIALIZEPROC>("eglInitialize")),
        ChooseConfig(lib.get<PFNEGLCHOOSECONFIGPROC>("eglChooseConfig")),
        BindAPI(lib.get<PFNEGLBINDAPIPROC>("eglBindAPI")),
        CreateContext(lib.get<PFNEGLCREATECONTEXTPROC>("eglCreateContext")),
        MakeCurrent(lib.get<PFNEGLMAKECURRENTPROC>("eglMakeCurrent")),
        DestroyContext(lib.get<PFNEGLDESTROYCONTEXTPROC>("eglDestroyContext")) {}
  PFNEGLGETPROCADDRESSPROC GetProcAddress;
  PFNEGLGETERRORPROC GetError;
  PFNEGLINITIALIZEPROC Initialize;
  PFNEGLCHOOSECONFIGPROC ChooseConfig;
  PFNEGLBINDAPIPROC BindAPI;
  PFNEGLCREATECONTEXTPROC CreateContext;
  PFNEGLMAKECURRENTPROC MakeCurrent;
  PFNEGLDESTROYCONTEXTPROC DestroyContext;
};

const EglApi& egl() {
  static const GlLibrary lib("libEGL.so.1", "EGL", false);
  static const EglApi api(lib);
  return api;
}

[[noreturn]] void fail(const std::string& what) {
  std::ostringstream msg;
  msg << "EGL: " << what << " (error 0x" << std::hex << egl().GetError() << ")";
  throw RunError(msg.str());
}

// One display per process, initialised once.
EGLDisplay surfaceless_display() {
  static EGLDisplay display = [] {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        egl().GetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) fail("eglGetPlatformDisplayEXT is not available");
    EGLDisplay d =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d == EGL_NO_DISPLAY) fail("no surfaceless Mesa display");
    EGLint major = 0, minor = 0;
    if (!egl().Initialize(d, &major, &minor)) fail("eglInitialize failed");
    return d;
  }();
  return display;
}

class EglContext : public GlContext {
 public:
  EglContext() : display_(surfaceless_display()) {
    const EglApi& api = egl();
    const EGLint attribs[] = {EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT,
                              EGL_RED_SIZE,
                              8,
                              EGL_GREEN_SIZE,
                              8,
                              EGL_BLUE_SIZE,
                              8,
                              EGL_ALPHA_SIZE,
                              8,
                              EGL_DEPTH_SIZE,
                              24,
                              EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT,
                              EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!api.ChooseConfig(display_, attribs, &config, 1, &count) || count < 1) {
      fail("no RGBA8 + depth24 desktop OpenGL config");
    }
    if (!api.BindAPI(EGL_OPENGL_API)) fail("cannot bind the desktop OpenGL API");
    context_ = api.CreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) fail("eglCreateContext failed");
    make_current();
  }
  ~EglContext() override {
    egl().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    egl().DestroyContext(display_, context_);
  }
  void make_current() override {
    if (!egl().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      fail("eglMakeCurrent failed");
    }
  }
  world::GlBackend backend() const override { return world::GlBackend::Egl; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace cvarl::vision
