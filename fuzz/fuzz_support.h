// Shared by the libFuzzer targets (fuzz/*_fuzz.cc, docs/reliability.md).
//
// A parser meets bad input by throwing cvarl::InputError with a one-line
// message that names the input; that is the documented outcome, so the
// harness accepts it after checking the message. Anything else (another
// exception, a crash, a sanitizer report, a broken property of what was
// parsed) escapes or aborts, and libFuzzer saves the input as a crash.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cvarl/core/error.h"

namespace cvarl::fuzz {

// Aborts with a message when `ok` is false: a property of a parsed value or
// of an error message that must always hold.
inline void check(bool ok, const char* what, const std::string& detail = "") {
  if (ok) return;
  std::fprintf(stderr, "cvarl fuzz: property failed: %s %s\n", what, detail.c_str());
  std::abort();
}

// Runs `parse` on the input; an InputError must be one non-empty line that
// starts with `source` (the file name the parser was given).
template <typename Parse>
int run(const std::string& source, Parse&& parse) {
  try {
    parse();
  } catch (const cvarl::InputError& e) {
    const std::string msg = e.what();
    check(!msg.empty(), "error message is empty");
    check(msg.find('\n') == std::string::npos, "error message is one line:", msg);
    check(msg.rfind(source, 0) == 0, "error message names the file:", msg);
  }
  return 0;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace cvarl::fuzz
