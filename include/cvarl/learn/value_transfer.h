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
//   QTable q_real = transfer_values(q_sim, cells_sim, cells_real, qz_real.num_cells());
#pragma once

#include <vector>

#include "cvarl/learn/q_table.h"

namespace cvarl::learn {

// Throws InputError when the sample lists differ in length or are empty, or
// a cell index is out of range.
QTable transfer_values(const QTable& old_q, const std::vector<int>& old_cells,
                       const std::vector<int>& new_cells, int new_num_states);

}  // namespace cvarl::learn
