// Checked access to JSON values: every failure is an InputError naming the
// file and the key path ("results.json: key 'table1[2].n': expected an
// integer, got string").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace cvarl::report::internal {

class JsonAccess {
 public:
  explicit JsonAccess(std::string source) : source_(std::move(source)) {}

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
  long long integer(const nlohmann::json& parent, const std::string& path,
                    const std::string& key) const;
  bool boolean(const nlohmann::json& parent, const std::string& path, const std::string& key) const;

  // Checks that `value` (at `path`) is a number and returns it.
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

}  // namespace cvarl::report::internal
