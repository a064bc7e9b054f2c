#include "cvarl/core/toml_reader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstdint>

#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"

namespace cvarl {

TomlReader::TomlReader(const toml::table* table, std::string source, std::string prefix,
                       UnknownKey unknown)
    : table_(table), source_(std::move(source)), prefix_(std::move(prefix)), unknown_(unknown) {}

const toml::node* TomlReader::get(const std::string& key) {
  seen_.insert(key);
  if (table_ == nullptr) return nullptr;
  return table_->get(key);
}

std::string TomlReader::where(const toml::node* node) const {
  if (node != nullptr && node->source().begin.line > 0)
    return fmt::format("{}:{}", source_, node->source().begin.line);
  return source_;
}

std::string TomlReader::key_path(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void TomlReader::fail(const std::string& key, const std::string& what) const {
  const toml::node* n = table_ != nullptr ? table_->get(key) : nullptr;
  throw InputError(fmt::format("{}: {}: {}", where(n), key_path(key), what));
}

void TomlReader::check_range(const std::string& key, double v, double lo, double hi,
                             const std::string& entry) const {
  if (!std::isfinite(v) || v < lo || v > hi) {
    fail(key, fmt::format("{}must be in [{}, {}], got {}", entry, lo, hi, v));
  }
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
  check_range(key, v, lo, hi, "");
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

std::vector<double> TomlReader::numbers(const std::string& key, const std::vector<double>& def,
                                        double lo, double hi, const std::string& meaning) {
  const toml::node* n = get(key);
  if (n == nullptr) return def;
  const toml::array* arr = n->as_array();
  if (arr == nullptr) {
    fail(key, meaning.empty() ? "expected an array of numbers"
                              : fmt::format("expected an array of numbers ({})", meaning));
  }
  std::vector<double> out;
  for (const toml::node& e : *arr) {
    const std::string entry = fmt::format("entry {}: ", out.size() + 1);
    double v = 0;
    if (auto f = e.value_exact<double>()) {
      v = *f;
    } else if (auto i = e.value_exact<int64_t>()) {
      v = static_cast<double>(*i);
    } else {
      fail(key, meaning.empty()
                    ? entry + "expected a number"
                    : fmt::format("{}expected a number (an array of numbers, {})", entry, meaning));
    }
    check_range(key, v, lo, hi, entry);
    out.push_back(v);
  }
  return out;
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
    if (*i < lo || *i > hi)
      fail(key, fmt::format("entries must be in [{}, {}], got {}", lo, hi, *i));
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

void TomlReader::read(const std::string& key, double& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
    if (!std::isfinite(*v)) fail(key, "must be a finite number");
    out = *v;
    return;
  }
  fail(key, "must be a number");
}

void TomlReader::read(const std::string& key, int& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_integer()) fail(key, "must be an integer");
  const std::int64_t v = n->as_integer()->get();
  if (v < -2147483647 || v > 2147483647) fail(key, "is out of range");
  out = static_cast<int>(v);
}

void TomlReader::read(const std::string& key, std::string& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_string()) fail(key, "must be a string");
  out = n->as_string()->get();
}

void TomlReader::read(const std::string& key, bool& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_boolean()) fail(key, "must be true or false");
  out = n->as_boolean()->get();
}

void TomlReader::colour(const std::string& key, std::array<double, 3>& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != 3) fail(key, "must be an array of 3 numbers in [0, 1]");
  for (size_t i = 0; i < 3; ++i) {
    auto v = (*a)[i].value<double>();
    // Written so that NaN fails too.
    if (!v || !((*a)[i].is_number()) || !(*v >= 0 && *v <= 1))
      fail(key, "must be an array of 3 numbers in [0, 1]");
    out[i] = *v;
  }
}

void TomlReader::range(const std::string& key, double& lo, double& hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (n->is_number()) {
    lo = hi = *n->value<double>();
    if (!std::isfinite(lo)) fail(key, "must be finite");
    return;
  }
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
    fail(key, "must be a number or a [min, max] pair of numbers");
  lo = *(*a)[0].value<double>();
  hi = *(*a)[1].value<double>();
  if (!std::isfinite(lo) || !std::isfinite(hi)) fail(key, "must be finite");
  if (lo > hi) fail(key, "min must not exceed max");
}

const toml::table* TomlReader::table(const std::string& key) {
  const toml::node* n = get(key);
  if (n == nullptr) return nullptr;
  if (!n->is_table()) fail(key, "must be a table");
  return n->as_table();
}

const toml::array* TomlReader::array(const std::string& key) {
  const toml::node* n = get(key);
  if (n == nullptr) return nullptr;
  if (!n->is_array()) fail(key, "must be an array");
  return n->as_array();
}

void TomlReader::finish() const {
  if (table_ == nullptr) return;
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (seen_.count(key)) continue;
    if (unknown_ == UnknownKey::Trailing) fail(key, "unknown key");
    throw InputError(fmt::format("{}: unknown key {}", where(&v), key_path(key)));
  }
}

}  // namespace cvarl
