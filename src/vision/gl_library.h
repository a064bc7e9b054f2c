// Loads a GL platform library (libEGL, libOSMesa) at run time instead of
// linking it, to steer MuJoCo 2.2's GL loader: mjr_makeContext takes the
// first of eglGetProcAddress, OSMesaGetProcAddress, glXGetProcAddressARB
// visible in the process's global scope. glXGetProcAddressARB is always
// there (OpenCV's core library depends on libGLX); through glvnd it serves
// EGL contexts too. So libEGL is loaded locally (a failed EGL start leaves
// no trace and OSMesa can still take over) and libOSMesa globally (its
// loader must win over GLX's). Linking both would make MuJoCo always pick
// EGL. (Internal to vision/.)
#pragma once

#include <string>

namespace cvarl::vision {

class GlLibrary {
 public:
  // Throws RunError("<what>: cannot load <soname>: ...") on failure.
  GlLibrary(const char* soname, const std::string& what, bool global);
  // The library stays loaded for the life of the process (MuJoCo keeps its
  // function pointers), so there is no destructor work.
  template <typename Fn>
  Fn get(const char* symbol) const {
    return reinterpret_cast<Fn>(lookup(symbol));
  }

 private:
  void* lookup(const char* symbol) const;
  void* handle_ = nullptr;
  std::string what_;
};

}  // namespace cvarl::vision
