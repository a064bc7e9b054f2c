// Strict reading of one TOML table: every key must be consumed by one of the
// getters, every value of the right type and range; finish() reports the
// first key nobody asked for. Errors are cvarl::InputError naming the file,
// the line where toml++ knows it, and the full dotted key:
//   "configs/x.toml:12: learn.gamma: must be in [0, 1], got 1.5"
// Two families of getters:
//   - bounded getters (number, integer, boolean, string, numbers, integers,
//     strings) return the value or the default, checking type and range
//     ("expected a number", "must be in [lo, hi], got v");
//   - read() overloads, colour and range leave their output unchanged when
//     the key is absent and check only the type ("must be a number"); the
//     caller checks ranges afterwards.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <set>
#include <string>
#include <vector>

namespace cvarl {

class TomlReader {
 public:
  // How finish() words a key nobody asked for.
  enum class UnknownKey {
    Leading,   // "<file>:<line>: unknown key <prefix>.<key>"
    Trailing,  // "<file>:<line>: <prefix>.<key>: unknown key"
  };

  // `table` may be null (section absent: every getter gives its default).
  // `prefix` is the dotted path of the table ("learn", "world.ball"), empty
  // for the root.
  TomlReader(const toml::table* table, std::string source, std::string prefix,
             UnknownKey unknown = UnknownKey::Leading);

  double number(const std::string& key, double def, double lo, double hi);
  int integer(const std::string& key, int def, int lo, int hi);
  bool boolean(const std::string& key, bool def);
  // A string, one of `allowed` when it is not empty.
  std::string string(const std::string& key, const std::string& def,
                     const std::vector<std::string>& allowed);
  // An array of numbers, each in [lo, hi] ("entry N: ..." names a bad one);
  // `meaning` (e.g. "one per robot") is added to the type errors.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& def, double lo,
                              double hi, const std::string& meaning = "");
  std::vector<int> integers(const std::string& key, const std::vector<int>& def, int lo, int hi);
  // An array of strings, each one of `allowed` (when not empty).
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& def,
                                   const std::vector<std::string>& allowed);

  // Each leaves `out` unchanged when the key is absent.
  void read(const std::string& key, double& out);  // finite
  void read(const std::string& key, int& out);
  void read(const std::string& key, std::string& out);
  void read(const std::string& key, bool& out);
  void colour(const std::string& key, std::array<double, 3>& out);  // 3 numbers in [0, 1]
  // A [min, max] pair of numbers or one number (min = max).
  void range(const std::string& key, double& lo, double& hi);

  bool has(const std::string& key) const { return table_ != nullptr && table_->contains(key); }
  // Nested table or array, nullptr when absent; throws when of another type.
  const toml::table* table(const std::string& key);
  const toml::array* array(const std::string& key);

  // Throws for the first key of the table that no getter asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // "<prefix>.<key>" (or `key` for the root).
  std::string key_path(const std::string& key) const;
  const std::string& source() const { return source_; }

 private:
  const toml::node* get(const std::string& key);
  std::string where(const toml::node* node) const;
  void check_range(const std::string& key, double v, double lo, double hi,
                   const std::string& entry) const;

  const toml::table* table_;
  std::string source_;
  std::string prefix_;
  UnknownKey unknown_;
  std::set<std::string> seen_;
};

}  // namespace cvarl
