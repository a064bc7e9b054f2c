#include "cvarl/experiment/toml_reader.h"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl::experiment {

TomlReader::TomlReader(const toml::table* table, std::string source, std::string prefix)
    : table_(table), source_(std::move(source)), prefix_(std::move(prefix)) {}

const toml::node* TomlReader::get(const std::string& key) {
  seen_.insert(key);
  if (table_ == nullptr) return nullptr;
  return table_->get(key);
}

void TomlReader::fail(const std::string& key, const std::string& what) const {
  std::string where = source_;
  if (table_ != nullptr) {
    if (const toml::node* n = table_->get(key)) {
      where += fmt::format(":{}", n->source().begin.line);
    }
  }
  throw InputError(fmt::format("{}: {}{}: {}", where, prefix_.empty() ? "" : prefix_ + ".", key, what));
}

double TomlReader::number(const std::string& key, double def, double lo, double hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return def;
  double v = 0;
  if (auto f = n->value_exact<double>()) {
    v = *f;
  } else if (auto i = n->value_exact<int64_t>()) {
    v = static_cast<double>(*i);
  } else {
    fail(key, "expected a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    fail(key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  }
  return v;
}

int TomlReader::integer(const std::string& key, int def, int lo, int hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return def;
  auto i = n->value_exact<int64_t>();
  if (!i) fail(key, "expected an integer");
  if (*i < lo || *i > hi) fail(key, fmt::format("must be in [{}, {}], got {}", lo, hi, *i));
  return static_cast<int>(*i);
}

bool TomlReader::boolean(const std::string& key, bool def) {
  const toml::node* n = get(key);
  if (n == nullptr) return def;
  auto b = n->value_exact<bool>();
  if (!b) fail(key, "expected true or false");
  return *b;
}

std::string TomlReader::string(const std::string& key, const std::string& def,
                               const std::vector<std::string>& allowed) {
  const toml::node* n = get(key);
  if (n == nullptr) return def;
  auto s = n->value_exact<std::string>();
  if (!s) fail(key, "expected a string");
  if (!allowed.empty()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == *s;
    if (!ok) {
      fail(key,
           fmt::format("must be one of {}, got \"{}\"", fmt::join(allowed, ", "), printable(*s)));
    }
  }
  return *s;
}

std::vector<int> TomlReader::integers(const std::string& key, const std::vector<int>& def, int lo,
                                      int hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return def;
  const toml::array* arr = n->as_array();
  if (arr == nullptr) fail(key, "expected an array of integers");
  std::vector<int> out;
  for (const auto& e : *arr) {
    auto i = e.value_exact<int64_t>();
    if (!i) fail(key, "expected an array of integers");
    if (*i < lo || *i > hi) fail(key, fmt::format("entries must be in [{}, {}], got {}", lo, hi, *i));
    out.push_back(static_cast<int>(*i));
  }
  return out;
}

std::vector<std::string> TomlReader::strings(const std::string& key,
                                             const std::vector<std::string>& def,
                                             const std::vector<std::string>& allowed) {
  const toml::node* n = get(key);
  if (n == nullptr) return def;
  const toml::array* arr = n->as_array();
  if (arr == nullptr) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *arr) {
    auto s = e.value_exact<std::string>();
    if (!s) fail(key, "expected an array of strings");
    bool ok = allowed.empty();
    for (const auto& a : allowed) ok = ok || a == *s;
    if (!ok) {
      fail(key, fmt::format("entries must be one of {}, got \"{}\"", fmt::join(allowed, ", "),
                            printable(*s)));
    }
    out.push_back(*s);
  }
  return out;
}

void TomlReader::finish() const {
  if (table_ == nullptr) return;
  for (const auto& [k, v] : *table_) {
    std::string key(k.str());
    if (!seen_.count(key)) {
      throw InputError(fmt::format("{}:{}: unknown key {}{}", source_, k.source().begin.line,
                                   prefix_.empty() ? "" : prefix_ + ".", key));
    }
  }
}

}  // namespace cvarl::experiment
