// RowRanges: positions as ranges, against the list they stand for.

#include "engine/runner/row_ranges.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace buckle::study {
namespace {

TEST(RowRanges, HoldsThePositionsInOrderWithARangePerGap) {
  std::mt19937 rng(3);
  std::bernoulli_distribution pending(0.3);
  std::vector<int64_t> list;
  RowRanges r;
  std::size_t gaps = 0;
  for (int64_t p = 0; p < 5000; ++p)
    if (pending(rng)) {
      if (!list.empty() && list.back() != p - 1) ++gaps;
      list.push_back(p);
      r.append(p);
    }
  ASSERT_EQ(r.size(), static_cast<int64_t>(list.size()));
  EXPECT_EQ(r.ranges(), gaps + 1);
  for (std::size_t j = 0; j < list.size(); ++j) ASSERT_EQ(r.at(static_cast<int64_t>(j)), list[j]) << j;
}

TEST(RowRanges, AFreshRunIsOneRange) {
  RowRanges r;
  for (int64_t p = 0; p < 100000; ++p) r.append(p);
  EXPECT_EQ(r.ranges(), 1u);
  EXPECT_EQ(r.at(99999), 99999);
  RowRanges s;
  s.append(10, 20);
  s.append(20, 25);  // touches: joined
  s.append(30, 31);
  EXPECT_EQ(s.ranges(), 2u);
  EXPECT_EQ(s.size(), 16);
  EXPECT_EQ(s.at(14), 24);
  EXPECT_EQ(s.at(15), 30);
}

TEST(RowRanges, RefusesRangesOutOfOrderAndPositionsOutside) {
  RowRanges r;
  r.append(5, 8);
  EXPECT_THROW(r.append(7), std::invalid_argument);
  EXPECT_THROW(r.append(9, 9), std::invalid_argument);
  EXPECT_THROW(r.at(3), std::out_of_range);
  EXPECT_THROW(r.at(-1), std::out_of_range);
}

}  // namespace
}  // namespace buckle::study
