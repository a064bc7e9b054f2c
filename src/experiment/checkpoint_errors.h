// What every checkpoint reader shares (private to src/experiment): the
// one-line InputError "<where>: <what>" of a damaged record, and an int
// read with cvarl::integer_in's checks.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"

namespace cvarl::experiment::internal {

[[noreturn]] inline void damaged(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

inline int int_from(const nlohmann::json& j, const std::string& where, const std::string& key) {
  return static_cast<int>(cvarl::integer_in(j, where, key, std::numeric_limits<int>::min(),
                                            std::numeric_limits<int>::max()));
}

}  // namespace cvarl::experiment::internal
