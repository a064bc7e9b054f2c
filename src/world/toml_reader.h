// Strict reading of one TOML table: every key must be consumed by one of
// the typed getters, finish() reports the first key nobody asked for.
// Errors name "<source>:<line>: <dotted key>: <reason>". Internal to the
// world module (src/world/spec_toml.cc).
#pragma once

#include <toml++/toml.h>

#include <array>
#include <set>
#include <string>

namespace cvarl::world::detail {

class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string path, const std::string& source);

  // Each getter leaves `out` unchanged when the key is absent.
  void number(const char* key, double& out);
  void integer(const char* key, int& out);
  void text(const char* key, std::string& out);
  void boolean(const char* key, bool& out);
  void colour(const char* key, std::array<double, 3>& out);
  // A [min, max] pair of numbers or one number (min = max).
  void range(const char* key, double& lo, double& hi);
  bool has(const char* key) const { return table_.contains(key); }
  // Nested table or nullptr when absent; throws when it is not a table.
  const toml::table* table(const char* key);
  const toml::array* array(const char* key);
  // Throws for keys that none of the getters consumed.
  void finish() const;

  [[noreturn]] void fail(const char* key, const std::string& reason) const;
  std::string key_path(const char* key) const { return path_ + "." + key; }
  const std::string& source() const { return source_; }

 private:
  const toml::node* get(const char* key);
  std::string where(const toml::node* node) const;

  const toml::table& table_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> used_;
};

}  // namespace cvarl::world::detail
