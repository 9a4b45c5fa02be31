// summarize(): hand-computed statistics, closed forms (an arithmetic sequence; Spearman without
// ties = 1 - 6 sum d^2 / (n (n^2 - 1))), ties, and which rows count. Tolerance 1e-12 relative:
// the values are sums of a few dozen terms of exactly representable numbers.

#include "engine/io/summary.h"

#include <gtest/gtest.h>

#include <cmath>

namespace buckle::io {
namespace {

constexpr double kTol = 1e-12;

TEST(Summary, HandComputedDescription) {
  // x = 2 4 4 4 5 5 7 9: mean 5, sum of squared deviations 32, std = sqrt(32 / 7).
  // numpy 'linear' quantiles: h = 7 p; Q(.05) = 2 + .35 * 2 = 2.7, Q(.25) = x1 + .75 (x2 - x1)
  // = 4, Q(.5) = 4.5, Q(.75) = 5 + .25 * 2 = 5.5, Q(.95) = 7 + .65 * 2 = 8.3.
  const std::vector<double> levels{0.05, 0.25, 0.5, 0.75, 0.95};
  const QuantityStats s = describe_values({9, 4, 2, 5, 4, 7, 4, 5}, levels);
  EXPECT_EQ(s.count, 8);
  EXPECT_NEAR(s.mean, 5.0, kTol);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), kTol);
  EXPECT_EQ(s.min, 2);
  EXPECT_EQ(s.max, 9);
  const std::vector<double> expected{2.7, 4.0, 4.5, 5.5, 8.3};
  ASSERT_EQ(s.quantiles.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(s.quantiles[k], expected[k], kTol) << levels[k];
  EXPECT_EQ(s.quantile_levels, levels);
}

TEST(Summary, QuantileEndsAndInterpolation) {
  const std::vector<double> x{1, 2, 3, 4};
  EXPECT_EQ(quantile_linear(x, 0.0), 1);
  EXPECT_EQ(quantile_linear(x, 1.0), 4);
  EXPECT_NEAR(quantile_linear(x, 0.25), 1.75, kTol);
  EXPECT_NEAR(quantile_linear(x, 0.5), 2.5, kTol);
  EXPECT_EQ(quantile_linear({7}, 0.3), 7);
}

// x_i = i, i = 0 .. n-1: mean (n-1)/2, sample variance n (n+1) / 12, Q(p) = (n-1) p exactly.
TEST(Summary, ArithmeticSequenceClosedForm) {
  const int n = 101;
  std::vector<double> x;
  for (int i = n - 1; i >= 0; --i) x.push_back(i);
  const std::vector<double> levels{0.0, 0.013, 0.5, 0.777, 1.0};
  const QuantityStats s = describe_values(x, levels);
  EXPECT_NEAR(s.mean, (n - 1) / 2.0, kTol * n);
  EXPECT_NEAR(s.std, std::sqrt(n * (n + 1) / 12.0), kTol * n);
  for (std::size_t k = 0; k < levels.size(); ++k) EXPECT_NEAR(s.quantiles[k], (n - 1) * levels[k], kTol * n);
}

TEST(Summary, TooFewValues) {
  const QuantityStats none = describe_values({}, {0.5});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.std));
  EXPECT_TRUE(std::isnan(none.min));
  EXPECT_TRUE(std::isnan(none.quantiles[0]));
  const QuantityStats one = describe_values({3.5}, {0.1, 0.9});
  EXPECT_EQ(one.mean, 3.5);
  EXPECT_TRUE(std::isnan(one.std));  // divisor n - 1 = 0 (numpy ddof=1 gives nan too)
  EXPECT_EQ(one.quantiles, (std::vector<double>{3.5, 3.5}));
}

TEST(Summary, AverageRanksForTies) {
  EXPECT_EQ(average_ranks({10, 20, 20, 30}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(average_ranks({5, 5, 5}), (std::vector<double>{2, 2, 2}));
  EXPECT_EQ(average_ranks({3, 1, 2}), (std::vector<double>{3, 1, 2}));
}

TEST(Summary, SpearmanClosedFormWithoutTies) {
  // y is x with neighbours swapped: d = 1 -1 1 -1 0, sum d^2 = 4, rho = 1 - 6*4 / (5*24) = 0.8.
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8, kTol);
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {10, 20, 30, 40, 1000}), 1.0, kTol);  // monotone, not linear
  EXPECT_NEAR(spearman({1, 2, 3}, {3, 2, 1}), -1.0, kTol);
}

TEST(Summary, SpearmanWithTies) {
  // ranks y = 1 2 3.5 5 3.5; deviations from 3: x -2 -1 0 1 2, y -2 -1 .5 2 .5:
  // sxy = 4 + 1 + 0 + 2 + 1 = 8, sxx = 10, syy = 9.5: rho = 8 / sqrt(95).
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 8 / std::sqrt(95.0), kTol);
}

TEST(Summary, SpearmanUndefined) {
  EXPECT_TRUE(std::isnan(spearman({1}, {2})));
  EXPECT_TRUE(std::isnan(spearman({}, {})));
  EXPECT_TRUE(std::isnan(spearman({1, 1, 1}, {1, 2, 3})));  // constant parameter
  EXPECT_THROW(spearman({1, 2}, {1}), std::invalid_argument);
}

SampleRow row(const std::string& status, double F_max, double F_eigen, std::vector<double> p) {
  SampleRow r;
  r.status = status;
  r.F_max_N = F_max;
  r.F_max_eigen_N = F_eigen;
  r.parameters = std::move(p);
  return r;
}

TEST(Summary, CountsOnlyOkRowsWithFiniteValues) {
  const double nan = kNotEvaluated;
  const std::vector<SampleRow> rows{
      row("ok", 3000, 3100, {1, 5}),     row("ok", 3010, nan, {2, 5}),
      row("error", 1, 1, {3, 5}),        row("ok", nan, 3120, {4, 5}),
      row("ok", 3030, 3130, {5, 5}),     row("pending", 99, 99, {6, 5}),
  };
  const SummaryData s = summarize(rows, 2, {0.5});
  EXPECT_EQ(s.n_completed, 6);
  EXPECT_EQ(s.n_ok, 4);
  EXPECT_EQ(s.n_error, 1);
  EXPECT_EQ(s.F_max_N.count, 3);  // 3000 3010 3030
  EXPECT_NEAR(s.F_max_N.mean, 9040.0 / 3, 1e-9);
  EXPECT_EQ(s.F_max_N.min, 3000);
  EXPECT_EQ(s.F_max_N.max, 3030);
  EXPECT_EQ(s.F_max_N.quantiles, std::vector<double>{3010});
  EXPECT_EQ(s.F_max_eigen_N.count, 3);  // 3100 3120 3130
  EXPECT_EQ(s.F_max_eigen_N.quantiles, std::vector<double>{3120});
  // parameter 0 grows with both quantities over the rows that count; parameter 1 is constant.
  EXPECT_NEAR(s.spearman_F_max[0], 1.0, kTol);
  EXPECT_TRUE(std::isnan(s.spearman_F_max[1]));
  EXPECT_NEAR(s.spearman_F_max_eigen[0], 1.0, kTol);
  EXPECT_TRUE(std::isnan(s.spearman_F_max_eigen[1]));
}

TEST(Summary, ColumnsByPositionGiveTheRowsSummaryInAnyOrderOfCompletion) {
  // SummaryColumns (summary.h): rows set by position, in any order, give bit-for-bit the
  // summary of the completed rows listed by position; positions never set do not count.
  // Values with rounding in their sums (thirds): summed in the order of setting below instead of
  // by position, the squared deviations of F_max give another last bit (checked), so std shows it.
  const double nan = kNotEvaluated;
  std::vector<SampleRow> rows;
  for (int i = 0; i < 9; ++i)
    rows.push_back(row(i == 4 ? "error" : "ok", 3000 + i / 3.0 + (i % 2) * 7.1, i == 6 ? nan : 3100 - i / 7.0,
                       {i * 0.3, 5.0 - i * i / 11.0}));
  // positions 9..11 are never completed; the parameters come from the lookup (the plan's role)
  SummaryColumns columns(12, 2, [&rows](std::size_t p, std::size_t j) { return rows.at(p).parameters.at(j); });
  for (int p : {8, 0, 5, 3, 1, 7, 2, 6, 4}) columns.set(static_cast<std::size_t>(p), rows[static_cast<std::size_t>(p)]);
  const SummaryData a = summarize(columns, {0.05, 0.5, 0.95});
  const SummaryData b = summarize(rows, 2, {0.05, 0.5, 0.95});
  EXPECT_EQ(a.n_completed, 9);
  EXPECT_EQ(a.n_ok, 8);
  EXPECT_EQ(a.n_error, 1);
  EXPECT_EQ(a.n_completed, b.n_completed);
  EXPECT_EQ(a.F_max_N.mean, b.F_max_N.mean);
  EXPECT_EQ(a.F_max_N.std, b.F_max_N.std);
  EXPECT_EQ(a.F_max_N.quantiles, b.F_max_N.quantiles);
  EXPECT_EQ(a.F_max_eigen_N.count, 7);
  EXPECT_EQ(a.F_max_eigen_N.mean, b.F_max_eigen_N.mean);
  EXPECT_EQ(a.spearman_F_max, b.spearman_F_max);
  EXPECT_EQ(a.spearman_F_max_eigen, b.spearman_F_max_eigen);
  EXPECT_TRUE(columns.error(4));
  EXPECT_FALSE(columns.completed(10));
  EXPECT_THROW(columns.set(0, row("ok", 1, 1, {1})), std::invalid_argument);
}

TEST(Summary, ParametersComeFromTheLookupOnlyForRowsThatCount) {
  // The columns keep no parameter values: Spearman reads them through the lookup, once per
  // parameter for every ok row with a finite F_max or F_max_eigen, and never for other rows.
  const double nan = kNotEvaluated;
  const std::vector<SampleRow> rows{row("ok", 3000, nan, {0, 0}), row("ok", 3010, nan, {0, 0}),
                                    row("error", 1, 1, {0, 0}), row("ok", 3020, nan, {0, 0}),
                                    row("ok", nan, nan, {0, 0})};
  std::vector<int> calls(rows.size() * 2, 0);
  SummaryColumns columns(rows.size(), 2, [&](std::size_t p, std::size_t j) {
    ++calls.at(p * 2 + j);
    return j == 0 ? static_cast<double>(p) : -static_cast<double>(p);  // rising, falling
  });
  for (std::size_t p = 0; p < rows.size(); ++p) columns.set(p, rows[p]);
  const SummaryData s = summarize(columns, {0.5});
  EXPECT_NEAR(s.spearman_F_max[0], 1.0, kTol);
  EXPECT_NEAR(s.spearman_F_max[1], -1.0, kTol);
  EXPECT_TRUE(std::isnan(s.spearman_F_max_eigen[0]));
  EXPECT_EQ(calls, (std::vector<int>{1, 1, 1, 1, 0, 0, 1, 1, 0, 0}));
}

TEST(Summary, RefusesInconsistentRows) {
  EXPECT_THROW(summarize({row("ok", 1, 1, {1})}, 2, {0.5}), std::invalid_argument);
  EXPECT_THROW(summarize({}, 0, {1.5}), std::invalid_argument);
  const SummaryData empty = summarize({}, 3, {0.5});
  EXPECT_EQ(empty.n_completed, 0);
  EXPECT_EQ(empty.spearman_F_max.size(), 3u);
  EXPECT_TRUE(std::isnan(empty.F_max_N.quantiles[0]));
}

}  // namespace
}  // namespace buckle::io
