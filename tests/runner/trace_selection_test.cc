// worst_rows: the `count` ok rows with the lowest F_max (F_max_eigen where the ramp did not run),
// against a full sort of the same rows; ties by position, rows without either value last,
// failed rows never.

#include "engine/runner/trace_selection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace buckle::study {
namespace {

io::SampleRow row(const char* status, double F_max, double F_eigen) {
  io::SampleRow r;
  r.status = status;
  r.F_max_N = F_max;
  r.F_max_eigen_N = F_eigen;
  return r;
}

TEST(WorstRows, LowestFirstTiesByPositionNaNLastFailedNever) {
  const double nan = std::nan("");
  const std::vector<io::SampleRow> rows{row("ok", 3000, nan),   row("error", 1, 1),    row("ok", nan, 2990),
                                        row("ok", 3000, 2000),  row("ok", nan, nan),   row("ok", 2500, nan)};
  EXPECT_EQ(worst_rows(rows, 10), (std::vector<int64_t>{5, 2, 0, 3, 4}));
  EXPECT_EQ(worst_rows(rows, 3), (std::vector<int64_t>{5, 2, 0}));
  EXPECT_EQ(worst_rows(rows, 0), std::vector<int64_t>{});
}

TEST(WorstRows, EqualsAFullSortOverManyBlocks) {
  // More rows than one block (io::kBlockRows), values with many ties.
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> value(0, 300), status(0, 9);
  std::vector<io::SampleRow> rows;
  for (int i = 0; i < 5000; ++i) rows.push_back(row(status(rng) == 0 ? "error" : "ok", 3000 + value(rng), 0));
  std::vector<int64_t> all;
  for (int64_t p = 0; p < static_cast<int64_t>(rows.size()); ++p)
    if (rows[static_cast<size_t>(p)].status == "ok") all.push_back(p);
  std::stable_sort(all.begin(), all.end(), [&](int64_t a, int64_t b) {
    return rows[static_cast<size_t>(a)].F_max_N < rows[static_cast<size_t>(b)].F_max_N;
  });
  for (int count : {1, 17, 400}) {
    const std::vector<int64_t> expected(all.begin(), all.begin() + count);
    EXPECT_EQ(worst_rows(rows, count), expected) << count;
  }
}

}  // namespace
}  // namespace buckle::study
