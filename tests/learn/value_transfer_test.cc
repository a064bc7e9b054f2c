// transfer_values: per-cell means of the old values, the overall mean for
// cells without samples.
#include "cvarl/learn/value_transfer.h"

#include <gtest/gtest.h>

#include "cvarl/core/error.h"

namespace cvarl::learn {
namespace {

TEST(ValueTransfer, NewCellsTakeTheMeanOfTheOldValuesTheyCover) {
  QTable old_q(3, 2);
  old_q.set(0, 0, 1.0);
  old_q.set(1, 0, 3.0);
  old_q.set(2, 1, -2.0);
  // New cell 0 covers old 0 and old 1 (twice); new cell 1 covers old 2;
  // new cell 2 sees no sample.
  QTable q = transfer_values(old_q, {0, 1, 1, 2}, {0, 0, 0, 1}, 3);
  EXPECT_EQ(q.num_states(), 3);
  EXPECT_DOUBLE_EQ(q.value(0, 0), (1.0 + 3.0 + 3.0) / 3.0);
  EXPECT_DOUBLE_EQ(q.value(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(q.value(1, 1), -2.0);
  EXPECT_DOUBLE_EQ(q.value(2, 0), 7.0 / 4.0);
  EXPECT_DOUBLE_EQ(q.value(2, 1), -2.0 / 4.0);
  EXPECT_THROW(transfer_values(old_q, {0}, {0, 1}, 3), InputError);
  EXPECT_THROW(transfer_values(old_q, {3}, {0}, 3), InputError);
}

// The mean of two rows can prefer an action neither row prefers; the mode
// keeps the majority's row, greedy action included.
TEST(ValueTransfer, ModeCopiesTheRowOfTheMostFrequentOldCell) {
  QTable old_q(3, 3);
  const double rows[3][3] = {{1.0, 0.0, 0.9}, {0.0, 1.0, 0.9}, {0.2, 0.1, 0.0}};
  for (int s = 0; s < 3; ++s) {
    for (int a = 0; a < 3; ++a) old_q.set(s, a, rows[s][a]);
  }
  // New cell 0: old 0 three times, old 1 twice. New cell 1: old 1 and old 2
  // once each (a tie: the lower index, 1). New cell 2: no sample.
  const std::vector<int> old_cells = {0, 1, 0, 1, 0, 1, 2}, new_cells = {0, 0, 0, 0, 0, 1, 1};
  QTable mean = transfer_values(old_q, old_cells, new_cells, 3, TransferRule::kMean);
  EXPECT_EQ(mean.best_action(0), 2);  // 0.6, 0.4, 0.9: neither old cell's choice
  QTable mode = transfer_values(old_q, old_cells, new_cells, 3, TransferRule::kMode);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(mode.value(0, a), rows[0][a]);
    EXPECT_EQ(mode.value(1, a), rows[1][a]);
    EXPECT_DOUBLE_EQ(mode.value(2, a), mean.value(2, a));  // the overall mean, as kMean
  }
  EXPECT_EQ(mode.best_action(0), 0);
}

}  // namespace
}  // namespace cvarl::learn
