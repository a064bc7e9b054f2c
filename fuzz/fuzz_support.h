// Shared by the libFuzzer targets (fuzz/*_fuzz.cc, docs/reliability.md).
//
// A parser meets bad input by throwing cvarl::InputError with a one-line
// message that names the input; that is the documented outcome, so the
// harness accepts it after checking the message. Anything else (another
// exception, a crash, a sanitizer report, a broken property of what was
// parsed) escapes or aborts, and libFuzzer saves the input as a crash.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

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
// starts with `source` (the file name the parser was given). `waive` may
// rewrite the message first to leave out a known, documented defect (see
// its callers; each is an open finding in docs/reliability.md).
template <typename Parse, typename Waive>
int run(const std::string& source, Parse&& parse, Waive&& waive) {
  try {
    parse();
  } catch (const cvarl::InputError& e) {
    const std::string msg = waive(std::string(e.what()));
    check(!msg.empty(), "error message is empty");
    check(msg.find('\n') == std::string::npos, "error message is one line:", msg);
    check(msg.rfind(source, 0) == 0, "error message names the file:", msg);
  }
  return 0;
}

template <typename Parse>
int run(const std::string& source, Parse&& parse) {
  return run(source, std::forward<Parse>(parse), [](std::string msg) { return msg; });
}

// OPEN FINDING (docs/reliability.md): the JSON readers of learn/ quote
// strings of the file (a "format", a quantiser "method", a schedule "kind",
// a module "name") in their messages without core/printable.h, so a string
// holding a newline (the JSON escape \n) makes a message of several lines.
// The fix belongs in src/learn; until then the Q-table and agent targets
// cut every string of the parsed file out of a message before checking it,
// which waives exactly the newlines and bytes that come from those strings.
inline void collect_strings(const nlohmann::json& j, std::vector<std::string>& out) {
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (!s.empty()) out.push_back(s);
  } else if (j.is_structured()) {
    for (const auto& item : j.items()) {
      if (j.is_object()) out.push_back(item.key());
      collect_strings(item.value(), out);
    }
  }
}

inline std::string without_strings_of(const nlohmann::json& j, std::string msg) {
  std::vector<std::string> strings;
  collect_strings(j, strings);
  // Longest first, so that a string is not cut apart by one it contains.
  std::sort(strings.begin(), strings.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  for (const std::string& s : strings) {
    if (s.find_first_of("\n\r") == std::string::npos) continue;  // only the ones that break lines
    for (size_t at = msg.find(s); at != std::string::npos; at = msg.find(s, at)) {
      msg.erase(at, s.size());
    }
  }
  return msg;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace cvarl::fuzz
