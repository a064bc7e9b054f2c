// transfer_values: each new cell takes the row of the old cell most of its
// samples come from; cells without samples take the overall mean.
#include "cvarl/learn/value_transfer.h"

#include <gtest/gtest.h>

#include "cvarl/core/error.h"

namespace cvarl::learn {
namespace {

// The mean of two rows can prefer an action neither row prefers (here 0.6,
// 0.4, 0.9 for new cell 0); the mode keeps the majority's row, greedy
// action included.
TEST(ValueTransfer, NewCellsCopyTheRowOfTheMostFrequentOldCell) {
  QTable old_q(3, 3);
  const double rows[3][3] = {{1.0, 0.0, 0.9}, {0.0, 1.0, 0.9}, {0.2, 0.1, 0.0}};
  for (int s = 0; s < 3; ++s) {
    for (int a = 0; a < 3; ++a) old_q.set(s, a, rows[s][a]);
  }
  // New cell 0: old 0 three times, old 1 twice. New cell 1: old 1 and old 2
  // once each (a tie: the lower index, 1). New cell 2: no sample.
  const std::vector<int> old_cells = {0, 1, 0, 1, 0, 1, 2}, new_cells = {0, 0, 0, 0, 0, 1, 1};
  QTable q = transfer_values(old_q, old_cells, new_cells, 3);
  EXPECT_EQ(q.num_states(), 3);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(q.value(0, a), rows[0][a]);
    EXPECT_EQ(q.value(1, a), rows[1][a]);
  }
  EXPECT_EQ(q.best_action(0), 0);
  // The overall mean over the 7 samples: 3 x row 0 + 3 x row 1 + row 2.
  EXPECT_DOUBLE_EQ(q.value(2, 0), (3 * 1.0 + 3 * 0.0 + 0.2) / 7.0);
  EXPECT_DOUBLE_EQ(q.value(2, 1), (3 * 0.0 + 3 * 1.0 + 0.1) / 7.0);
  EXPECT_DOUBLE_EQ(q.value(2, 2), (3 * 0.9 + 3 * 0.9 + 0.0) / 7.0);
}

TEST(ValueTransfer, MismatchedOrOutOfRangeSamplesAreInputErrors) {
  QTable old_q(3, 2);
  EXPECT_THROW(transfer_values(old_q, {0}, {0, 1}, 3), InputError);
  EXPECT_THROW(transfer_values(old_q, {}, {}, 3), InputError);
  EXPECT_THROW(transfer_values(old_q, {3}, {0}, 3), InputError);
  EXPECT_THROW(transfer_values(old_q, {0}, {3}, 3), InputError);
}

}  // namespace
}  // namespace cvarl::learn
