// Checked JSON readers shared by the learn module's file formats.
//
// Each throws cvarl::InputError with one line "<where>: key '<key>': <what>",
// where `where` names the file (or the object inside it) being read, so a bad
// Q table or quantiser file is reported by file and key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cvarl::learn {

// Parses `text` as JSON; InputError naming `where` on a syntax error.
nlohmann::json parse_json(const std::string& text, const std::string& where);

// The member `key` of object `j`; InputError when `j` is not an object or
// the key is missing.
const nlohmann::json& member(const nlohmann::json& j, const std::string& where,
                             const std::string& key);

// `j` as a finite double (null, NaN, infinity, strings refused). `key` is
// only used in the message.
double finite_number(const nlohmann::json& j, const std::string& where, const std::string& key);

// `j` as an integer in [lo, hi].
long long integer_in(const nlohmann::json& j, const std::string& where, const std::string& key,
                     long long lo, long long hi);

// `j` as an array of finite doubles.
std::vector<double> finite_vector(const nlohmann::json& j, const std::string& where,
                                  const std::string& key);

// `j` as an array of integers in [lo, hi].
std::vector<int> int_vector(const nlohmann::json& j, const std::string& where,
                            const std::string& key, int lo, int hi);

// `j` as a string.
std::string string_in(const nlohmann::json& j, const std::string& where, const std::string& key);

// Checks the "format" and "version" members of a file's top-level object.
void expect_format(const nlohmann::json& j, const std::string& where, const std::string& format,
                   int version);

// Throws InputError "<where>: key '<key>': not a finite number (NaN or
// infinity), refusing to write" when v is not finite.
void require_finite_for_write(double v, const std::string& where, const std::string& key);

}  // namespace cvarl::learn
