#include "cvarl/learn/json_util.h"

#include <cmath>
#include <limits>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl::learn {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw InputError(where + ": key '" + key + "': " + what);
}

}  // namespace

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
  if (it == j.end()) fail(where, key, "missing");
  return *it;
}

double finite_number(const nlohmann::json& j, const std::string& where, const std::string& key) {
  if (!j.is_number())
    fail(where, key, "expected a finite number, got " + std::string(j.type_name()));
  double v = j.get<double>();
  if (!std::isfinite(v)) fail(where, key, "not a finite number (NaN or infinity)");
  return v;
}

long long integer_in(const nlohmann::json& j, const std::string& where, const std::string& key,
                     long long lo, long long hi) {
  if (!j.is_number_integer()) fail(where, key, "expected an integer");
  long long v = j.is_number_unsigned()
                    ? static_cast<long long>(std::min<unsigned long long>(
                          j.get<unsigned long long>(),
                          static_cast<unsigned long long>(std::numeric_limits<long long>::max())))
                    : j.get<long long>();
  if (v < lo || v > hi) {
    fail(where, key,
         "value " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]");
  }
  return v;
}

std::vector<double> finite_vector(const nlohmann::json& j, const std::string& where,
                                  const std::string& key) {
  if (!j.is_array()) fail(where, key, "expected an array of numbers");
  std::vector<double> out;
  out.reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    out.push_back(finite_number(j[i], where, key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<int> int_vector(const nlohmann::json& j, const std::string& where,
                            const std::string& key, int lo, int hi) {
  if (!j.is_array()) fail(where, key, "expected an array of integers");
  std::vector<int> out;
  out.reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    out.push_back(
        static_cast<int>(integer_in(j[i], where, key + "[" + std::to_string(i) + "]", lo, hi)));
  }
  return out;
}

std::string string_in(const nlohmann::json& j, const std::string& where, const std::string& key) {
  if (!j.is_string()) fail(where, key, "expected a string");
  return j.get<std::string>();
}

void expect_format(const nlohmann::json& j, const std::string& where, const std::string& format,
                   int version) {
  std::string f = string_in(member(j, where, "format"), where, "format");
  if (f != format)
    fail(where, "format", "expected \"" + format + "\", got \"" + printable(f) + "\"");
  long long v = integer_in(member(j, where, "version"), where, "version", 1, 1000000);
  if (v != version) {
    fail(
        where, "version",
        "unsupported version " + std::to_string(v) + " (expected " + std::to_string(version) + ")");
  }
}

void require_finite_for_write(double v, const std::string& where, const std::string& key) {
  if (!std::isfinite(v))
    fail(where, key, "not a finite number (NaN or infinity), refusing to write");
}

}  // namespace cvarl::learn
