# Helpers that turn the folder layout into targets:
#   src/<m>/*.cc        -> static library cvarl_<m> (skipped while empty)
#   tests/<m>/*.cc      -> test_<m>, run by ctest
#   bench/<m>/*.cc      -> bench_<m> (Google Benchmark)
# The heavy third-party headers are compiled once per kind of target into
# a precompiled header (cvarl_pch below; CVARL_PCH=OFF turns it off): the
# libraries share cvarl_core's, the test programs test_core's, the
# benchmarks the first benchmark's, and the program and the Python module
# have their own. Most of a translation unit's compile time is parsing
# nlohmann/json, Eigen, fmt and GoogleTest. In the clang sanitizer build the
# fuzz configuration's force-included toml++ header (fuzz/CMakeLists.txt)
# comes first on every command line, the header's compilation included.
set(CVARL_MODULE_TARGETS "" CACHE INTERNAL "")
set(CVARL_MODULES "" CACHE INTERNAL "")

option(CVARL_PCH "Precompile the heavy third-party headers of every target" ON)

# cvarl_pch(target [header ...]): the common headers and the given ones;
# cvarl_pch(target REUSE owner): the header of the target owner.
function(cvarl_pch target)
  if(CVARL_PCH AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    if(ARGC EQUAL 3 AND ARGV1 STREQUAL "REUSE")
      target_precompile_headers(${target} REUSE_FROM ${ARGV2})
    else()
      target_precompile_headers(${target} PRIVATE <algorithm> <map> <memory> <random> <string>
        <vector> <Eigen/Core> <nlohmann/json.hpp> <fmt/format.h> ${ARGN})
    endif()
  endif()
endfunction()

# cvarl_pch_shared(target owner_var [header ...]): the first target of a
# kind (owner_var empty) compiles the header and becomes owner_var, the
# later ones reuse its. A macro, so that owner_var is the caller's variable.
macro(cvarl_pch_shared target owner_var)
  if(${owner_var})
    cvarl_pch(${target} REUSE ${${owner_var}})
  else()
    cvarl_pch(${target} ${ARGN})
    set(${owner_var} ${target})
  endif()
endmacro()

function(cvarl_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cc)
  if(srcs)
    add_library(cvarl_${name} STATIC ${srcs})
  else()
    add_library(cvarl_${name} INTERFACE)
  endif()
  get_target_property(type cvarl_${name} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(cvarl_${name} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(cvarl_${name} INTERFACE ${ARG_DEPS})
  else()
    target_include_directories(cvarl_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                             PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(cvarl_${name} PUBLIC ${ARG_DEPS})
    target_compile_definitions(cvarl_${name} PRIVATE CVARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CVARL_VERSION_STRING="${PROJECT_VERSION}")
    if(name STREQUAL "core")
      cvarl_pch(cvarl_core)
    else()
      cvarl_pch(cvarl_${name} REUSE cvarl_core)
    endif()
  endif()
  set(CVARL_MODULE_TARGETS ${CVARL_MODULE_TARGETS} cvarl_${name} CACHE INTERNAL "")
  set(CVARL_MODULES ${CVARL_MODULES} ${name} CACHE INTERNAL "")
endfunction()

function(cvarl_tests)
  set(pch_owner "")
  foreach(m ${CVARL_MODULES})
    file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${m}/*.cc)
    if(srcs)
      add_executable(test_${m} ${srcs})
      target_link_libraries(test_${m} PRIVATE cvarl_${m} GTest::gtest GTest::gmock GTest::gtest_main)
      target_include_directories(test_${m} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
      target_compile_definitions(test_${m} PRIVATE
        CVARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        CVARL_BINARY="${CMAKE_BINARY_DIR}/bin/cvarl")
      cvarl_pch_shared(test_${m} pch_owner <gtest/gtest.h>)
      gtest_discover_tests(test_${m} DISCOVERY_TIMEOUT 120
        PROPERTIES LABELS ${m} ENVIRONMENT "CVARL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    endif()
  endforeach()
  # Tests of the command-line program as a whole (tests/cli/*.cc).
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cli/*.cc)
  if(srcs)
    add_executable(test_cli ${srcs})
    target_link_libraries(test_cli PRIVATE ${CVARL_MODULE_TARGETS} GTest::gtest GTest::gmock GTest::gtest_main)
    target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(test_cli PRIVATE
      CVARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CVARL_BINARY="${CMAKE_BINARY_DIR}/bin/cvarl")
    add_dependencies(test_cli cvarl)
    cvarl_pch_shared(test_cli pch_owner <gtest/gtest.h>)
    gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 120 PROPERTIES LABELS cli)
  endif()
endfunction()

function(cvarl_benches)
  set(pch_owner "")
  foreach(m ${CVARL_MODULES})
    file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/${m}/*.cc)
    if(srcs)
      add_executable(bench_${m} ${srcs})
      target_link_libraries(bench_${m} PRIVATE cvarl_${m} benchmark::benchmark benchmark::benchmark_main)
      target_include_directories(bench_${m} PRIVATE ${PROJECT_SOURCE_DIR}/src)
      target_compile_definitions(bench_${m} PRIVATE CVARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      cvarl_pch_shared(bench_${m} pch_owner <benchmark/benchmark.h>)
    endif()
  endforeach()
endfunction()
