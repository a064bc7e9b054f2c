#include "cvarl/learn/value_transfer.h"

#include <map>

#include "cvarl/core/error.h"

namespace cvarl::learn {

QTable transfer_values(const QTable& old_q, const std::vector<int>& old_cells,
                       const std::vector<int>& new_cells, int new_num_states) {
  if (old_cells.empty() || old_cells.size() != new_cells.size()) {
    throw InputError("transfer_values: need the same non-zero number of old and new cells (got " +
                     std::to_string(old_cells.size()) + " and " + std::to_string(new_cells.size()) +
                     ")");
  }
  const int na = old_q.num_actions();
  QTable out(new_num_states, na);
  std::vector<double> overall(static_cast<size_t>(na), 0.0);
  // new cell -> (old cell -> samples)
  std::vector<std::map<int, long long>> from(static_cast<size_t>(new_num_states));
  for (size_t t = 0; t < old_cells.size(); ++t) {
    const int o = old_cells[t], c = new_cells[t];
    if (o < 0 || o >= old_q.num_states() || c < 0 || c >= new_num_states) {
      throw InputError("transfer_values: sample " + std::to_string(t) +
                       " has a cell index out of range");
    }
    const double* row = old_q.row(o);
    for (int a = 0; a < na; ++a) overall[static_cast<size_t>(a)] += row[a];
    ++from[static_cast<size_t>(c)][o];
  }
  const double n = static_cast<double>(old_cells.size());
  for (int c = 0; c < new_num_states; ++c) {
    const auto& m = from[static_cast<size_t>(c)];
    if (m.empty()) {
      for (int a = 0; a < na; ++a) out.value(c, a) = overall[static_cast<size_t>(a)] / n;
      continue;
    }
    int best = m.begin()->first;
    long long most = 0;
    for (const auto& [o, k] : m) {  // increasing o: the lowest index wins a tie
      if (k > most) {
        most = k;
        best = o;
      }
    }
    for (int a = 0; a < na; ++a) out.value(c, a) = old_q.value(best, a);
  }
  return out;
}

}  // namespace cvarl::learn
