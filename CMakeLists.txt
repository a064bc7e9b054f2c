cmake_minimum_required(VERSION 3.25)
project(cvarl VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(CVARL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CVARL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CVARL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CVARL_WERROR "Treat warnings as errors" ON)
option(CVARL_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies ASan and UBSan)" OFF)
option(CVARL_PYTHON "Build the Python extension module _cvarl (python/, docs/python.md)" OFF)
# Position-independent code everywhere, so that the one build of the static
# libraries serves the program, the tests and the Python module alike.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CVARL_WERROR)
  add_compile_options(-Werror)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12's -Wrestrict misfires on std::string concatenation at -O2/-O3
  # (GCC bug 105329); nothing in cvarl calls memcpy on overlapping buffers.
  add_compile_options(-Wno-restrict)
  # -fPIC alone would make every global function interposable and so keep
  # GCC from inlining it within its own file; nothing in cvarl is interposed.
  add_compile_options(-fno-semantic-interposition)
endif()
if(CVARL_SANITIZE OR CVARL_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # A NaN or huge double cast to an integer: not in GCC's "undefined"
    # group (clang's has it).
    add_compile_options(-fsanitize=float-cast-overflow -fno-sanitize-recover=float-cast-overflow)
    add_link_options(-fsanitize=float-cast-overflow)
  else()
    # Known bugs of dependencies left out of the checks (the file says which).
    add_compile_options(-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/sanitizer-ignorelist.txt)
  endif()
endif()
if(CVARL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CVARL_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake ... (scripts/fuzz.sh)")
  endif()
  # Coverage feedback for libFuzzer in every library; only the fuzz targets
  # link the fuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(cmake/Dependencies.cmake)
include(cmake/Modules.cmake)

# The library, one static archive per module, in data-path order. A module
# links only the modules before it (see docs/architecture.md).
cvarl_module(core     DEPS Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt tomlplusplus::tomlplusplus)
cvarl_module(sysid    DEPS cvarl_core Eigen3::Eigen)
cvarl_module(world    DEPS cvarl_core tomlplusplus::tomlplusplus mujoco::mujoco)
# Not opencv_imgcodecs: it loads about 120 shared libraries into every cvarl
# process (0.1 s of CPU at start-up); frames are encoded with libpng
# (src/experiment/png_encode.h), and only a vision test reads PNGs with it.
cvarl_module(vision   DEPS cvarl_world opencv_core opencv_imgproc ${CVARL_GL_LIBS})
cvarl_module(env      DEPS cvarl_world cvarl_vision)
cvarl_module(learn    DEPS cvarl_core Eigen3::Eigen)
cvarl_module(experiment DEPS cvarl_sysid cvarl_env cvarl_learn PNG::PNG)
cvarl_module(report   DEPS cvarl_experiment PkgConfig::CAIRO PkgConfig::CMARK GIF::GIF)

file(GLOB CVARL_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cvarl/*.cc)
add_executable(cvarl ${CVARL_APP_SOURCES})
target_link_libraries(cvarl PRIVATE ${CVARL_MODULE_TARGETS} CLI11::CLI11)
target_compile_definitions(cvarl PRIVATE CVARL_VERSION="${PROJECT_VERSION}"
  CVARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cvarl_pch(cvarl <CLI/CLI.hpp>)

if(CVARL_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  cvarl_tests()
  target_link_libraries(test_vision PRIVATE opencv_imgcodecs)
endif()
if(CVARL_BUILD_BENCH)
  cvarl_benches()
endif()
if(CVARL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(CVARL_PYTHON)
  add_subdirectory(python)
endif()
