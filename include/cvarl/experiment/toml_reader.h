// Strict reading of one TOML table: every key must be known, every value of
// the right type and range. Errors are cvarl::InputError naming the file, the
// full dotted key and, where toml++ knows it, the line:
//   "configs/x.toml:12: learn.gamma: must be in (0, 1), got 1.5"
#pragma once

#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace cvarl::experiment {

class TomlReader {
 public:
  // `table` may be null (section absent: every getter returns its default).
  TomlReader(const toml::table* table, std::string source, std::string prefix);

  double number(const std::string& key, double def, double lo, double hi);
  int integer(const std::string& key, int def, int lo, int hi);
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key, const std::string& def,
                     const std::vector<std::string>& allowed);
  // An array of strings, each one of `allowed` (when not empty).
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& def,
                                   const std::vector<std::string>& allowed);
  std::vector<int> integers(const std::string& key, const std::vector<int>& def, int lo, int hi);

  // Throws for any key of the table that no getter asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const toml::node* get(const std::string& key);
  const toml::table* table_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> seen_;
};

}  // namespace cvarl::experiment
