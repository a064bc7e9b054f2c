#include "vision/gl_library.h"

#include <dlfcn.h>

#include "cvarl/core/error.h"

namespace cvarl::vision {

GlLibrary::GlLibrary(const char* soname, const std::string& what, bool global) : what_(what) {
  handle_ = dlopen(soname, RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
  if (!handle_) {
    const char* err = dlerror();
    throw RunError(what + ": cannot load " + soname + ": " + (err ? err : "unknown error"));
  }
}

void* GlLibrary::lookup(const char* symbol) const {
  void* p = dlsym(handle_, symbol);
  if (!p) throw RunError(what_ + ": missing function " + symbol);
  return p;
}

}  // namespace cvarl::vision
