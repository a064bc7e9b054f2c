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

}  // namespace
}  // namespace cvarl::learn
