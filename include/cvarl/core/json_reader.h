// Checked reading of JSON files: every failure is one cvarl::InputError line
// "<where>: key '<key>': <what>", where `where` names the file (or the object
// inside it) and `key` the key path ("results.json: key 'table1[2].n':
// expected an integer, got string").
//
// Two forms over the same messages:
//   - free functions on a value already looked up (member, finite_number,
//     integer_in, ...), used by the model, Q table, quantiser, agent and
//     checkpoint files;
//   - JsonReader, bound to one file, looking members up by key path (the
//     run directory's results.json).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cvarl {

// Throws InputError "<where>: key '<key>': <what>".
[[noreturn]] void json_fail(const std::string& where, const std::string& key,
                            const std::string& what);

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

// Members looked up by key path in one file; `path` is the dotted path of
// the parent object ("" for the top level).
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  // Parses `text`; a syntax error names the file and the byte offset.
  nlohmann::json parse(const std::string& text) const;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const;

  // The member `key` of the object `parent` (at `path`); throws when absent.
  const nlohmann::json& member(const nlohmann::json& parent, const std::string& path,
                               const std::string& key) const;
  const nlohmann::json& object(const nlohmann::json& parent, const std::string& path,
                               const std::string& key) const;
  const nlohmann::json& array(const nlohmann::json& parent, const std::string& path,
                              const std::string& key) const;
  std::string string(const nlohmann::json& parent, const std::string& path,
                     const std::string& key) const;
  double number(const nlohmann::json& parent, const std::string& path,
                const std::string& key) const;
  // An integer, or a float with an integral value below 9e15.
  long long integer(const nlohmann::json& parent, const std::string& path,
                    const std::string& key) const;
  bool boolean(const nlohmann::json& parent, const std::string& path, const std::string& key) const;

  // Checks that `value` (at `path`) is a finite number and returns it.
  double as_number(const nlohmann::json& value, const std::string& path) const;

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  std::string source_;
};

}  // namespace cvarl
