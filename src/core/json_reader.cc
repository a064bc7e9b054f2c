#include "cvarl/core/json_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl {

void json_fail(const std::string& where, const std::string& key, const std::string& what) {
  throw InputError(where + ": key '" + key + "': " + what);
}

nlohmann::json parse_json(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(where + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::exception& e) {
    // e.g. a number too large for a double ("1e999"): not a finite value.
    throw InputError(where + ": not a valid cvarl file: " + printable(e.what(), 200));
  }
}

const nlohmann::json& member(const nlohmann::json& j, const std::string& where,
                             const std::string& key) {
  if (!j.is_object())
    throw InputError(where + ": expected a JSON object holding key '" + key + "'");
  auto it = j.find(key);
  if (it == j.end()) json_fail(where, key, "missing");
  return *it;
}

double finite_number(const nlohmann::json& j, const std::string& where, const std::string& key) {
  if (!j.is_number())
    json_fail(where, key, "expected a finite number, got " + std::string(j.type_name()));
  double v = j.get<double>();
  if (!std::isfinite(v)) json_fail(where, key, "not a finite number (NaN or infinity)");
  return v;
}

long long integer_in(const nlohmann::json& j, const std::string& where, const std::string& key,
                     long long lo, long long hi) {
  if (!j.is_number_integer()) json_fail(where, key, "expected an integer");
  long long v = j.is_number_unsigned()
                    ? static_cast<long long>(std::min<unsigned long long>(
                          j.get<unsigned long long>(),
                          static_cast<unsigned long long>(std::numeric_limits<long long>::max())))
                    : j.get<long long>();
  if (v < lo || v > hi) {
    json_fail(where, key,
              "value " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  }
  return v;
}

std::vector<double> finite_vector(const nlohmann::json& j, const std::string& where,
                                  const std::string& key) {
  if (!j.is_array()) json_fail(where, key, "expected an array of numbers");
  std::vector<double> out;
  out.reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    out.push_back(finite_number(j[i], where, key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<int> int_vector(const nlohmann::json& j, const std::string& where,
                            const std::string& key, int lo, int hi) {
  if (!j.is_array()) json_fail(where, key, "expected an array of integers");
  std::vector<int> out;
  out.reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    out.push_back(
        static_cast<int>(integer_in(j[i], where, key + "[" + std::to_string(i) + "]", lo, hi)));
  }
  return out;
}

std::string string_in(const nlohmann::json& j, const std::string& where, const std::string& key) {
  if (!j.is_string()) json_fail(where, key, "expected a string");
  return j.get<std::string>();
}

void expect_format(const nlohmann::json& j, const std::string& where, const std::string& format,
                   int version) {
  std::string f = string_in(member(j, where, "format"), where, "format");
  if (f != format)
    json_fail(where, "format", "expected \"" + format + "\", got \"" + printable(f) + "\"");
  long long v = integer_in(member(j, where, "version"), where, "version", 1, 1000000);
  if (v != version) {
    json_fail(
        where, "version",
        "unsupported version " + std::to_string(v) + " (expected " + std::to_string(version) + ")");
  }
}

void require_finite_for_write(double v, const std::string& where, const std::string& key) {
  if (!std::isfinite(v))
    json_fail(where, key, "not a finite number (NaN or infinity), refusing to write");
}

nlohmann::json JsonReader::parse(const std::string& text) const {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(fmt::format("{}: not valid JSON at byte {}", source_, e.byte));
  } catch (const nlohmann::json::exception& e) {
    // out_of_range.406: a number too large for a double ("1e999").
    throw InputError(fmt::format("{}: not a valid cvarl file: {}", source_, printable(e.what())));
  }
}

void JsonReader::fail(const std::string& path, const std::string& what) const {
  json_fail(source_, path, what);
}

const nlohmann::json& JsonReader::member(const nlohmann::json& parent, const std::string& path,
                                         const std::string& key) const {
  if (!parent.is_object()) fail(path.empty() ? "(top level)" : path, "expected an object");
  auto it = parent.find(key);
  if (it == parent.end()) fail(join(path, key), "missing");
  return *it;
}

const nlohmann::json& JsonReader::object(const nlohmann::json& parent, const std::string& path,
                                         const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_object())
    fail(join(path, key), fmt::format("expected an object, got {}", v.type_name()));
  return v;
}

const nlohmann::json& JsonReader::array(const nlohmann::json& parent, const std::string& path,
                                        const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_array()) fail(join(path, key), fmt::format("expected an array, got {}", v.type_name()));
  return v;
}

std::string JsonReader::string(const nlohmann::json& parent, const std::string& path,
                               const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_string())
    fail(join(path, key), fmt::format("expected a string, got {}", v.type_name()));
  return v.get<std::string>();
}

double JsonReader::as_number(const nlohmann::json& value, const std::string& path) const {
  if (!value.is_number()) fail(path, fmt::format("expected a number, got {}", value.type_name()));
  double d = value.get<double>();
  if (!std::isfinite(d)) fail(path, "expected a finite number");
  return d;
}

double JsonReader::number(const nlohmann::json& parent, const std::string& path,
                          const std::string& key) const {
  return as_number(member(parent, path, key), join(path, key));
}

long long JsonReader::integer(const nlohmann::json& parent, const std::string& path,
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

bool JsonReader::boolean(const nlohmann::json& parent, const std::string& path,
                         const std::string& key) const {
  const auto& v = member(parent, path, key);
  if (!v.is_boolean())
    fail(join(path, key), fmt::format("expected true or false, got {}", v.type_name()));
  return v.get<bool>();
}

}  // namespace cvarl
