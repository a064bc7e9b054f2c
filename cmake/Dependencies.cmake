# Every dependency comes from Debian 12 (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Qhull REQUIRED)   # MuJoCo's CMake target needs it
find_package(mujoco REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# GitHub-flavoured Markdown (tables) to HTML: the summaries in report form.
pkg_check_modules(CMARK REQUIRED IMPORTED_TARGET libcmark-gfm)
find_package(GIF REQUIRED)
find_package(PNG REQUIRED)
# libEGL and libOSMesa are required but never linked: vision/ loads them at
# run time (src/vision/gl_library.h). Linking them would put
# eglGetProcAddress in the global scope whenever the linker keeps unused
# libraries (GCC drops --as-needed under -fsanitize, clang never passes it),
# and MuJoCo's GL loader would then bind EGL for an OSMesa context.
find_library(CVARL_EGL_LIB EGL REQUIRED)
find_library(CVARL_OSMESA_LIB OSMesa REQUIRED)
find_library(CVARL_GL_LIB GL REQUIRED)
set(CVARL_GL_LIBS ${CVARL_GL_LIB})
if(CVARL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(CVARL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
