// Tests of engine/io/sobol_summary: rows bucketed by plan index (any row order, a shard's
// scattered rows), a failed or non-finite sample drops its group and is counted, incomplete
// groups are in neither count, and /summary carries the result through io::summarize.

#include "engine/io/sobol_summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/io/sobol_indices.h"
#include "engine/io/summary.h"

namespace buckle::io {
namespace {

constexpr std::size_t kP = 2;
constexpr int kN = 16;

double output(int k, int r) { return std::cos(0.9 * k + 0.4 * r) + 0.05 * k * (r + 1); }

std::vector<SampleRow> design_rows() {
  std::vector<SampleRow> rows;
  for (int k = 0; k < kN; ++k)
    for (int r = 0; r < static_cast<int>(kP) + 2; ++r) {
      SampleRow row;
      row.index = k * (static_cast<int>(kP) + 2) + r;
      row.parameters = {0.1 * r, 0.2 * k};
      row.status = "ok";
      row.F_max_eigen_N = output(k, r);
      row.F_max_N = 2 * output(k, r) + 1;
      rows.push_back(row);
    }
  return rows;
}

DesignLayout layout() {
  DesignLayout d;
  d.kind = DesignKind::saltelli;
  d.n_parameters = kP;
  d.groups = kN;
  d.bootstrap = 50;
  d.seed = 3;
  d.quantities = {"F_max_eigen_N"};
  return d;
}

// The estimator on the groups in `keep`, directly.
SobolIntervals expected(const std::vector<int>& keep) {
  std::vector<double> A, B;
  std::vector<std::vector<double>> AB(kP);
  for (int k : keep) {
    A.push_back(output(k, 0));
    B.push_back(output(k, 1));
    for (std::size_t j = 0; j < kP; ++j) AB[j].push_back(output(k, 2 + static_cast<int>(j)));
  }
  return sobol_indices_with_intervals(A, B, AB, 50, 3);
}

TEST(SobolSummary, AllGroupsAndAnyRowOrder) {
  std::vector<SampleRow> rows = design_rows();
  const SobolData d = sobol_summary(SampleRowsSource(rows, kP), layout());
  std::reverse(rows.begin(), rows.end());
  const SobolData reversed = sobol_summary(SampleRowsSource(rows, kP), layout());
  std::vector<int> all(kN);
  for (int k = 0; k < kN; ++k) all[k] = k;
  const SobolIntervals e = expected(all);
  ASSERT_EQ(d.quantities.size(), 1u);
  EXPECT_EQ(d.base_size, kN);
  EXPECT_EQ(d.bootstrap, 50);
  EXPECT_EQ(d.quantities[0].name, "F_max_eigen_N");
  EXPECT_EQ(d.quantities[0].groups_used, kN);
  EXPECT_EQ(d.quantities[0].groups_dropped, 0);
  EXPECT_EQ(d.quantities[0].first_order, e.estimate.first_order);
  EXPECT_EQ(d.quantities[0].total, e.estimate.total);
  EXPECT_EQ(d.quantities[0].total_ci, e.total_ci);
  EXPECT_EQ(reversed.quantities[0].first_order, d.quantities[0].first_order);
  EXPECT_EQ(reversed.quantities[0].first_order_ci, d.quantities[0].first_order_ci);
}

TEST(SobolSummary, AFailedSampleDropsItsGroup) {
  std::vector<SampleRow> rows = design_rows();
  rows[3 * (kP + 2) + 2].status = "error";  // group 3, AB^(0)
  rows[5 * (kP + 2) + 1].F_max_eigen_N = NAN;  // group 5, B: no value
  const SobolData d = sobol_summary(SampleRowsSource(rows, kP), layout());
  std::vector<int> keep;
  for (int k = 0; k < kN; ++k)
    if (k != 3 && k != 5) keep.push_back(k);
  const SobolIntervals e = expected(keep);
  EXPECT_EQ(d.quantities[0].groups_used, kN - 2);
  EXPECT_EQ(d.quantities[0].groups_dropped, 2);
  EXPECT_EQ(d.quantities[0].first_order, e.estimate.first_order);
  EXPECT_EQ(d.quantities[0].total_ci, e.total_ci);
}

TEST(SobolSummary, AShardAloneHasIncompleteGroupsInNeitherCount) {
  const std::vector<SampleRow> rows = design_rows();
  std::vector<SampleRow> shard;  // shard 1 of 2: even plan indices
  for (const SampleRow& r : rows)
    if (r.index % 2 == 0) shard.push_back(r);
  const SobolData d = sobol_summary(SampleRowsSource(shard, kP), layout());
  EXPECT_EQ(d.quantities[0].groups_used, 0);
  EXPECT_EQ(d.quantities[0].groups_dropped, 0);
  EXPECT_TRUE(std::isnan(d.quantities[0].first_order[0]));
}

TEST(SobolSummary, SummarizeCarriesItForSaltelliDesignsOnly) {
  const std::vector<SampleRow> rows = design_rows();
  DesignLayout two = layout();
  two.quantities = {"F_max_N", "F_max_eigen_N"};
  const SummaryData s = summarize(rows, kP, {0.5}, two);
  ASSERT_TRUE(s.sobol.has_value());
  ASSERT_EQ(s.sobol->quantities.size(), 2u);
  // F_max_N = 2 f + 1: the same indices (they are invariant under an affine map).
  for (std::size_t j = 0; j < kP; ++j)
    EXPECT_NEAR(s.sobol->quantities[0].first_order[j], s.sobol->quantities[1].first_order[j], 1e-12);
  EXPECT_FALSE(summarize(rows, kP, {0.5}).sobol.has_value());
  DesignLayout bad = layout();
  bad.quantities = {"F_cr_N"};
  EXPECT_THROW(sobol_summary(SampleRowsSource(rows, kP), bad), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::io
