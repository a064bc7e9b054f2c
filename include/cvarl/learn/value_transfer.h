// Carrying action values over to a new quantisation of the state.
//
// When the real environment's models are re-identified, the state vector
// (and its quantiser) changes, possibly growing in order; the paper then
// initialises the new action values "based on the action value functions in
// computer simulation". transfer_values() does this through paired samples:
// the same time steps quantised by the old quantiser (old_cells) and by the
// new one (new_cells).
//
//   new Q(c, .) = mean of old Q(old_cells[t], .) over the samples t with
//                 new_cells[t] == c;
//   a new cell no sample falls in gets the mean over all samples.
//
// That is TransferRule::kMean. The mean of rows from several old cells can
// rank the actions unlike any of them: measured on the real environment's
// re-identified models (seed 2), the transferred agents took the
// simulation agents' greedy action on only 56 % (shooter) and 69 % (passer)
// of the real steps. TransferRule::kMode copies instead the row of the old
// cell most of the new cell's samples come from (lowest index on a tie), so
// every new row is a row the simulation learned.
//
//   QTable q_real = transfer_values(q_sim, cells_sim, cells_real, qz_real.num_cells());
#pragma once

#include <vector>

#include "cvarl/learn/q_table.h"

namespace cvarl::learn {

// Throws InputError when the sample lists differ in length or are empty, or
// a cell index is out of range.
enum class TransferRule { kMean, kMode };

QTable transfer_values(const QTable& old_q, const std::vector<int>& old_cells,
                       const std::vector<int>& new_cells, int new_num_states,
                       TransferRule rule = TransferRule::kMean);

}  // namespace cvarl::learn
