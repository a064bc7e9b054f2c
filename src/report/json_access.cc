#include "report/json_access.h"

#include <fmt/format.h>

#include <cmath>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl::report::internal {

nlohmann::json JsonAccess::parse(const std::string& text) const {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(fmt::format("{}: not valid JSON at byte {}", source_, e.byte));
  } catch (const nlohmann::json::exception& e) {
    // out_of_range.406: a number too large for a double ("1e999").
    throw InputError(fmt::format("{}: not a valid cvarl file: {}", source_, printable(e.what())));
  }
}

void JsonAccess::fail(const std::string& path, const std::string& what) const {
  throw InputError(fmt::format("{}: key '{}': {}", source_, path, what));
}

const nlohmann::json& JsonAccess::member(const nlohmann::json& parent, const std::string& path,
                                         const std::string& key) const {
  if (!parent.is_object()) fail(path.empty() ? "(top level)" : path, "expected an object");
  auto it = parent.find(key);
  if (it == parent.end()) fail(join(path, key), "missing");
  return *it;
}

const nlohmann::json& JsonAccess::object(const nlohmann::json& parent, const std::string& path,
                                         const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_object())
    fail(join(path, key), fmt::format("expected an object, got {}", v.type_name()));
  return v;
}

const nlohmann::json& JsonAccess::array(const nlohmann::json& parent, const std::string& path,
                                        const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_array()) fail(join(path, key), fmt::format("expected an array, got {}", v.type_name()));
  return v;
}

std::string JsonAccess::string(const nlohmann::json& parent, const std::string& path,
                               const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_string())
    fail(join(path, key), fmt::format("expected a string, got {}", v.type_name()));
  return v.get<std::string>();
}

double JsonAccess::as_number(const nlohmann::json& value, const std::string& path) const {
  if (!value.is_number()) fail(path, fmt::format("expected a number, got {}", value.type_name()));
  double d = value.get<double>();
  if (!std::isfinite(d)) fail(path, "expected a finite number");
  return d;
}

double JsonAccess::number(const nlohmann::json& parent, const std::string& path,
                          const std::string& key) const {
  return as_number(member(parent, path, key), join(path, key));
}

long long JsonAccess::integer(const nlohmann::json& parent, const std::string& path,
                              const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (v.is_number_integer()) return v.get<long long>();
  if (v.is_number_float()) {
    double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15)
      return static_cast<long long>(d);
  }
  fail(join(path, key), fmt::format("expected an integer, got {}", v.type_name()));
}

bool JsonAccess::boolean(const nlohmann::json& parent, const std::string& path,
                         const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_boolean())
    fail(join(path, key), fmt::format("expected true or false, got {}", v.type_name()));
  return v.get<bool>();
}

}  // namespace cvarl::report::internal
