// Forced into every translation unit of the fuzz build (fuzz/CMakeLists.txt).
//
// toml++ 3.3.0 (Debian 12) calls parse_key() with a broken precondition on
// table headers such as "[\0", "[[[1]]]" or "[[=" (fixed upstream in
// marzer/tomlplusplus pull request 301). With assertions on, its
// TOML_ASSERT aborts; the release library cvarl links returns a parse
// error instead, which cvarl reports as file:line (found by fuzz_config;
// tests/world/config_fuzz_regression_test.cc keeps those inputs). The fuzz
// build runs toml++ as cvarl runs it: with its own assertions off, and so
// without TOML_ASSUME either (TOML_ASSERT_ASSUME falls back to TOML_ASSERT
// when NDEBUG is not defined). Eigen's and cvarl's assertions stay on.
#pragma once

#define TOML_ASSERT(expr) static_cast<void>(0)
