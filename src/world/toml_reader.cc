#include "world/toml_reader.h"

#include <cmath>

#include "cvarl/core/error.h"

namespace cvarl::world::detail {

TomlReader::TomlReader(const toml::table& table, std::string path, const std::string& source)
    : table_(table), path_(std::move(path)), source_(source) {}

std::string TomlReader::where(const toml::node* node) const {
  if (node != nullptr && node->source().begin.line > 0)
    return source_ + ":" + std::to_string(node->source().begin.line);
  return source_;
}

void TomlReader::fail(const char* key, const std::string& reason) const {
  throw InputError(where(table_.get(key)) + ": " + key_path(key) + ": " + reason);
}

const toml::node* TomlReader::get(const char* key) {
  used_.insert(key);
  return table_.get(key);
}

void TomlReader::number(const char* key, double& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
    if (!std::isfinite(*v)) fail(key, "must be a finite number");
    out = *v;
    return;
  }
  fail(key, "must be a number");
}

void TomlReader::integer(const char* key, int& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_integer()) fail(key, "must be an integer");
  const std::int64_t v = n->as_integer()->get();
  if (v < -2147483647 || v > 2147483647) fail(key, "is out of range");
  out = static_cast<int>(v);
}

void TomlReader::text(const char* key, std::string& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_string()) fail(key, "must be a string");
  out = n->as_string()->get();
}

void TomlReader::boolean(const char* key, bool& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_boolean()) fail(key, "must be true or false");
  out = n->as_boolean()->get();
}

void TomlReader::colour(const char* key, std::array<double, 3>& out) {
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

void TomlReader::range(const char* key, double& lo, double& hi) {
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

const toml::table* TomlReader::table(const char* key) {
  const toml::node* n = get(key);
  if (n == nullptr) return nullptr;
  if (!n->is_table()) fail(key, "must be a table");
  return n->as_table();
}

const toml::array* TomlReader::array(const char* key) {
  const toml::node* n = get(key);
  if (n == nullptr) return nullptr;
  if (!n->is_array()) fail(key, "must be an array");
  return n->as_array();
}

void TomlReader::finish() const {
  for (auto&& [k, v] : table_) {
    const std::string name(k.str());
    if (used_.count(name) == 0) throw InputError(where(&v) + ": unknown key " + path_ + "." + name);
  }
}

}  // namespace cvarl::world::detail
