// Carrying action values over to a new quantisation of the state.
//
// When the real environment's models are re-identified, the state vector
// (and its quantiser) changes, possibly growing in order; the paper then
// initialises the new action values "based on the action value functions in
// computer simulation". transfer_values() does this through paired samples:
// the same time steps quantised by the old quantiser (old_cells) and by the
// new one (new_cells). Each new cell takes the row of the old cell most of
// its samples come from (the lowest index on a tie), so every new row is a
// row the simulation learned; a new cell no sample falls in gets the mean
// row over all samples. (The mean of the rows a new cell covers can rank the
// actions unlike any of them: docs/experiments.md.)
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
