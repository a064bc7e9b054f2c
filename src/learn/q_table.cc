#include "cvarl/learn/q_table.h"

#include <cmath>
#include <limits>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"

namespace cvarl::learn {

namespace {
constexpr const char* kFormat = "cvarl.qtable";
constexpr int kVersion = 1;
// Keeps num_states * num_actions addressable and the JSON file sane.
constexpr long long kMaxEntries = 1LL << 31;
}  // namespace

QTable::QTable(int num_states, int num_actions, double initial_value)
    : num_states_(num_states), num_actions_(num_actions) {
  if (num_states <= 0 || num_actions <= 0) {
    throw InputError("Q table: num_states and num_actions must be positive (got " +
                     std::to_string(num_states) + " x " + std::to_string(num_actions) + ")");
  }
  if (static_cast<long long>(num_states) * num_actions > kMaxEntries) {
    throw InputError("Q table: " + std::to_string(num_states) + " x " +
                     std::to_string(num_actions) + " entries is too large");
  }
  values_.assign(static_cast<size_t>(num_states) * static_cast<size_t>(num_actions), initial_value);
}

int QTable::best_action(int s) const {
  const double* q = row(s);
  int best = 0;
  for (int a = 1; a < num_actions_; ++a) {
    if (q[a] > q[best]) best = a;
  }
  return best;
}

double QTable::max_value(int s) const {
  const double* q = row(s);
  double m = q[0];
  for (int a = 1; a < num_actions_; ++a) m = q[a] > m ? q[a] : m;
  return m;
}

bool QTable::all_finite() const {
  for (double v : values_) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

nlohmann::json QTable::to_json(const std::string& where) const {
  nlohmann::json rows = nlohmann::json::array();
  for (int s = 0; s < num_states_; ++s) {
    nlohmann::json r = nlohmann::json::array();
    for (int a = 0; a < num_actions_; ++a) {
      double v = value(s, a);
      if (!std::isfinite(v))  // the key is built only for the message
        require_finite_for_write(v, where,
                                 "values[" + std::to_string(s) + "][" + std::to_string(a) + "]");
      r.push_back(v);
    }
    rows.push_back(std::move(r));
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"num_states", num_states_},
          {"num_actions", num_actions_},
          {"values", std::move(rows)}};
}

QTable QTable::from_json(const nlohmann::json& j, const std::string& where) {
  expect_format(j, where, kFormat, kVersion);
  int ns = static_cast<int>(integer_in(member(j, where, "num_states"), where, "num_states", 1,
                                       std::numeric_limits<int>::max()));
  int na = static_cast<int>(
      integer_in(member(j, where, "num_actions"), where, "num_actions", 1, 1 << 16));
  if (static_cast<long long>(ns) * na > kMaxEntries) {
    throw InputError(where + ": key 'num_states': table too large");
  }
  const nlohmann::json& rows = member(j, where, "values");
  if (!rows.is_array() || rows.size() != static_cast<size_t>(ns)) {
    throw InputError(where + ": key 'values': expected " + std::to_string(ns) + " rows");
  }
  // Every row's length before the table is allocated: a short file must not
  // claim gigabytes (5000 empty rows of 65536 actions).
  for (int s = 0; s < ns; ++s) {
    const nlohmann::json& r = rows[static_cast<size_t>(s)];
    if (!r.is_array() || r.size() != static_cast<size_t>(na)) {
      throw InputError(where + ": key 'values[" + std::to_string(s) + "]': expected " +
                       std::to_string(na) + " action values");
    }
  }
  QTable q(ns, na);
  for (int s = 0; s < ns; ++s) {
    const std::string key = "values[" + std::to_string(s) + "]";
    const nlohmann::json& r = rows[static_cast<size_t>(s)];
    for (int a = 0; a < na; ++a) {
      q.set(s, a,
            finite_number(r[static_cast<size_t>(a)], where, key + "[" + std::to_string(a) + "]"));
    }
  }
  return q;
}

void QTable::save(const std::filesystem::path& path) const {
  write_file_atomic(path, to_json(path.string()).dump() + "\n");
}

QTable QTable::load(const std::filesystem::path& path) {
  const std::string where = path.string();
  return from_json(parse_json(read_text_file(path), where), where);
}

}  // namespace cvarl::learn
