// summarize(): hand-computed statistics, closed forms (an arithmetic sequence; Spearman without
// ties = 1 - 6 sum d^2 / (n (n^2 - 1))), ties, and which rows count. Tolerance 1e-12 relative:
// the values are sums of a few dozen terms of exactly representable numbers.

#include "engine/io/summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>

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

TEST(Summary, EqualValuesStayInRowOrder) {
  // -0.0 == 0.0: a tie, in row order, so min and max are the first and last zero's rows.
  std::vector<double> zeros(300, 0.0);
  zeros.front() = zeros.back() = -0.0;
  const QuantityStats negative = describe_values(zeros, {0.5});
  EXPECT_TRUE(std::signbit(negative.min));
  EXPECT_TRUE(std::signbit(negative.max));
  for (double& z : zeros) z = -z;
  const QuantityStats positive = describe_values(zeros, {0.5});
  EXPECT_FALSE(std::signbit(positive.min));
  EXPECT_FALSE(std::signbit(positive.max));
  EXPECT_EQ(average_ranks({0.0, -0.0, 1.0}), (std::vector<double>{1.5, 1.5, 3}));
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
  EXPECT_EQ(s.at("F_max_N").stats.count, 3);  // 3000 3010 3030
  EXPECT_NEAR(s.at("F_max_N").stats.mean, 9040.0 / 3, 1e-9);
  EXPECT_EQ(s.at("F_max_N").stats.min, 3000);
  EXPECT_EQ(s.at("F_max_N").stats.max, 3030);
  EXPECT_EQ(s.at("F_max_N").stats.quantiles, std::vector<double>{3010});
  EXPECT_EQ(s.at("F_max_eigen_N").stats.count, 3);  // 3100 3120 3130
  EXPECT_EQ(s.at("F_max_eigen_N").stats.quantiles, std::vector<double>{3120});
  // parameter 0 grows with both quantities over the rows that count; parameter 1 is constant.
  EXPECT_NEAR(s.at("F_max_N").spearman[0], 1.0, kTol);
  EXPECT_TRUE(std::isnan(s.at("F_max_N").spearman[1]));
  EXPECT_NEAR(s.at("F_max_eigen_N").spearman[0], 1.0, kTol);
  EXPECT_TRUE(std::isnan(s.at("F_max_eigen_N").spearman[1]));
}

// A source with rows not completed (as a results file during a run), counting what is read.
class FakeSource : public RowSource {
 public:
  FakeSource(std::vector<SampleRow> rows, std::vector<bool> completed, std::size_t n_parameters)
      : rows_(std::move(rows)), completed_(std::move(completed)), n_parameters_(n_parameters) {}
  int64_t rows() const override { return static_cast<int64_t>(rows_.size()); }
  std::size_t n_parameters() const override { return n_parameters_; }
  void read(int64_t first, int64_t count, int parameter, RowBlock& b) const override {
    EXPECT_LE(count, kBlockRows);
    if (first == 0) ++passes[parameter + 1];
    rows_read += count;
    SampleRowsSource(rows_, n_parameters_).read(first, count, parameter, b);
    for (int64_t k = 0; k < count; ++k)
      if (!completed_[static_cast<std::size_t>(first + k)]) b.state[static_cast<std::size_t>(k)] = RowState::not_completed;
  }
  mutable std::vector<int> passes = std::vector<int>(8, 0);  // [0]: no parameter, [1 + j]: parameter j
  mutable int64_t rows_read = 0;

 private:
  std::vector<SampleRow> rows_;
  std::vector<bool> completed_;
  std::size_t n_parameters_;
};

TEST(Summary, RowsNotCompletedDoNotCountAndRowsAreReadInBlocks) {
  // Rows 9..11 are not completed: the summary equals that of rows 0..8 bit for bit. The rows
  // are read once for the counts and once per parameter, in blocks.
  const double nan = kNotEvaluated;
  std::vector<SampleRow> rows;
  for (int i = 0; i < 12; ++i)
    rows.push_back(row(i == 4 ? "error" : "ok", 3000 + i / 3.0 + (i % 2) * 7.1, i == 6 ? nan : 3100 - i / 7.0,
                       {i * 0.3, 5.0 - i * i / 11.0}));
  std::vector<bool> completed(12, true);
  completed[9] = completed[10] = completed[11] = false;
  const FakeSource source(rows, completed, 2);
  const SummaryData a = summarize(source, {0.05, 0.5, 0.95});
  const SummaryData b = summarize(std::vector<SampleRow>(rows.begin(), rows.begin() + 9), 2, {0.05, 0.5, 0.95});
  EXPECT_EQ(a.n_completed, 9);
  EXPECT_EQ(a.n_ok, 8);
  EXPECT_EQ(a.n_error, 1);
  EXPECT_EQ(a.at("F_max_N").stats.mean, b.at("F_max_N").stats.mean);
  EXPECT_EQ(a.at("F_max_N").stats.std, b.at("F_max_N").stats.std);
  EXPECT_EQ(a.at("F_max_N").stats.quantiles, b.at("F_max_N").stats.quantiles);
  EXPECT_EQ(a.at("F_max_eigen_N").stats.count, 7);
  EXPECT_EQ(a.at("F_max_eigen_N").stats.mean, b.at("F_max_eigen_N").stats.mean);
  EXPECT_EQ(a.at("F_max_N").spearman, b.at("F_max_N").spearman);
  EXPECT_EQ(a.at("F_max_eigen_N").spearman, b.at("F_max_eigen_N").spearman);
  EXPECT_EQ(source.passes, (std::vector<int>{1, 1, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(source.rows_read, 3 * 12);
}

TEST(Summary, PerParameterReadsSkipBlocksWithoutRowsThatCount) {
  // Three blocks of rows; only the middle one has completed rows (a run's early summary over a
  // file of many rows): the parameters are read for that block only.
  const int64_t n = 3 * kBlockRows;
  std::vector<SampleRow> rows;
  std::vector<bool> completed;
  for (int64_t i = 0; i < n; ++i) {
    rows.push_back(row("ok", 3000 + static_cast<double>(i), kNotEvaluated, {static_cast<double>(i), 1.0}));
    completed.push_back(i >= kBlockRows && i < kBlockRows + 100);
  }
  const FakeSource source(rows, completed, 2);
  const SummaryData s = summarize(source, {0.5});
  EXPECT_EQ(s.n_completed, 100);
  EXPECT_NEAR(s.at("F_max_N").spearman[0], 1.0, kTol);
  EXPECT_EQ(source.rows_read, n + 2 * kBlockRows);
}

// An independent reference: sorting a copy (quantiles), ranks by counting, O(n^2).
double reference_rank(const std::vector<double>& v, double x) {
  double below = 0, equal = 0;
  for (double u : v) {
    below += u < x;
    equal += u == x;
  }
  return below + (equal + 1) / 2;
}
double reference_spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size()), m = (n + 1) / 2;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = reference_rank(x, x[i]) - m, dy = reference_rank(y, y[i]) - m;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  return sxy / std::sqrt(sxx * syy);
}

TEST(Summary, MatchesAReferenceWithTiesFailedRowsAndNonFiniteValues) {
  // 3000 rows with many ties (F_max on a 0.5 N grid, a parameter with 7 values), failed rows,
  // non-finite quantities and a parameter that is NaN in some rows, against an O(n^2) reference.
  const double nan = kNotEvaluated;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(3600, 150);
  std::vector<SampleRow> rows;
  for (int i = 0; i < 3000; ++i) {
    const double p0 = normal(rng), p1 = static_cast<double>(i % 7), p2 = i % 97 == 0 ? nan : std::sin(i * 1.0);
    const double F = std::round(2 * (p0 + 40 * p1 + normal(rng) / 3)) / 2;
    rows.push_back(row(i % 31 == 0 ? "error" : "ok", i % 53 == 0 ? nan : F, 3400 + p1 * 10 - p2, {p0, p1, p2}));
  }
  const std::vector<double> levels{0, 0.05, 0.25, 0.5, 0.75, 0.95, 1};
  const SummaryData s = summarize(SampleRowsSource(rows, 3), levels);
  // The reference, for each quantity and each parameter (p2 not finite everywhere: the quantity
  // ranked over the rows where it is).
  for (const auto& [value, name] : {std::pair{&SampleRow::F_max_N, "F_max_N"},
                                    std::pair{&SampleRow::F_max_eigen_N, "F_max_eigen_N"}}) {
    const QuantityStats* stats = &s.at(name).stats;
    const std::vector<double>* rho = &s.at(name).spearman;
    std::vector<double> sorted;
    for (const SampleRow& r : rows)
      if (r.status == "ok" && std::isfinite(r.*value)) sorted.push_back(r.*value);
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    double sum = 0, ss = 0;
    for (double v : sorted) sum += v;
    for (double v : sorted) ss += (v - sum / n) * (v - sum / n);
    EXPECT_EQ(stats->count, static_cast<int64_t>(n));
    EXPECT_NEAR(stats->mean, sum / n, 1e-12 * stats->mean);
    EXPECT_NEAR(stats->std, std::sqrt(ss / (n - 1)), 1e-12 * stats->std);
    EXPECT_EQ(stats->min, sorted.front());
    EXPECT_EQ(stats->max, sorted.back());
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const double h = (n - 1) * levels[k];
      const auto lo = static_cast<std::size_t>(h), hi = std::min(lo + 1, n - 1);
      EXPECT_NEAR(stats->quantiles[k], sorted[lo] + (h - lo) * (sorted[hi] - sorted[lo]), 1e-12 * sorted[hi]) << levels[k];
    }
    for (std::size_t j = 0; j < 3; ++j) {
      std::vector<double> x, y;
      for (const SampleRow& r : rows)
        if (r.status == "ok" && std::isfinite(r.*value) && std::isfinite(r.parameters[j])) {
          x.push_back(r.parameters[j]);
          y.push_back(r.*value);
        }
      EXPECT_NEAR((*rho)[j], reference_spearman(x, y), 1e-12) << j;
      // The rows it is over and its Fisher-z interval, by the formula written out.
      const auto m = static_cast<int64_t>(x.size());
      EXPECT_EQ(s.at(name).spearman_n[j], m) << j;
      const double z = std::atanh(reference_spearman(x, y)), h = 1.959964 * std::sqrt(1.06 / (m - 3.0));
      EXPECT_NEAR(s.at(name).spearman_ci[j].low, std::tanh(z - h), 1e-12) << j;
      EXPECT_NEAR(s.at(name).spearman_ci[j].high, std::tanh(z + h), 1e-12) << j;
    }
    // p2 is NaN in some rows (F_max_eigen too, there)
    if (std::string(name) == "F_max_N") {
      EXPECT_LT(s.at(name).spearman_n[2], s.at(name).spearman_n[0]);
    }
  }
  // F rises with p1: 40 sd(p1) = 80 N against the 150 N spread of p0, a correlation near
  // 80 / sqrt(80^2 + 150^2) = 0.47.
  EXPECT_NEAR(s.at("F_max_N").spearman[1], 0.45, 0.05);
}

// The intervals over the rows that count, against SciPy on the data set of
// spearman_interval_test.cc (ties in both columns; n = 12 ok rows with both finite):
//   /usr/bin/python3 -c 'import numpy as np, scipy.stats as st
//     x=[3.1,1.2,4.4,1.2,5.0,9.3,2.6,5.0,3.8,7.7,6.1,0.4]; y=[2.0,0.5,3.3,1.9,1.9,8.8,0.7,4.1,4.6,6.0,3.9,1.1]
//     r=st.spearmanr(x,y).statistic; h=1.959964*np.sqrt(1.06/9)
//     print(repr(r), repr(np.tanh(np.arctanh(r)-h)), repr(np.tanh(np.arctanh(r)+h)))'
//   -> 0.8189819326332775 0.44710990450420945 0.9494680673459491
// plus an error row and a row whose parameter 0 is NaN, which do not count; parameter 1 is
// constant (rho NaN, no interval), parameter 2 equals F_max (rho = 1: [1, 1]), parameter 3 is
// finite in 3 ok rows only (n < 4: rho defined, no interval).
TEST(Summary, SpearmanIntervalsAgreeWithScipy) {
  const double nan = kNotEvaluated;
  const std::vector<double> x{3.1, 1.2, 4.4, 1.2, 5.0, 9.3, 2.6, 5.0, 3.8, 7.7, 6.1, 0.4};
  const std::vector<double> y{2.0, 0.5, 3.3, 1.9, 1.9, 8.8, 0.7, 4.1, 4.6, 6.0, 3.9, 1.1};
  std::vector<SampleRow> rows;
  for (std::size_t i = 0; i < x.size(); ++i)
    rows.push_back(row("ok", y[i], -y[i], {x[i], 7.0, y[i], i < 3 ? static_cast<double>(i) : nan}));
  rows.push_back(row("error", 100, 100, {100, 7.0, 100, 100}));
  rows.push_back(row("ok", 50, -50, {nan, 7.0, 50, nan}));
  const SummaryData s = summarize(rows, 4, {0.5});
  const SummarisedQuantity& F = s.at("F_max_N");
  EXPECT_NEAR(F.spearman[0], 0.8189819326332775, 1e-14);
  EXPECT_EQ(F.spearman_n, (std::vector<int64_t>{12, 13, 13, 3}));
  EXPECT_NEAR(F.spearman_ci[0].low, 0.44710990450420945, 1e-14);
  EXPECT_NEAR(F.spearman_ci[0].high, 0.9494680673459491, 1e-14);
  EXPECT_TRUE(std::isnan(F.spearman[1]));
  EXPECT_TRUE(std::isnan(F.spearman_ci[1].low) && std::isnan(F.spearman_ci[1].high));
  EXPECT_NEAR(F.spearman[2], 1.0, 1e-15);
  EXPECT_EQ(F.spearman_ci[2].low, F.spearman[2]);
  EXPECT_EQ(F.spearman_ci[2].high, F.spearman[2]);
  EXPECT_FALSE(std::isnan(F.spearman[3]));
  EXPECT_TRUE(std::isnan(F.spearman_ci[3].low) && std::isnan(F.spearman_ci[3].high));
  // F_max_eigen = -F_max: the mirrored intervals.
  const SummarisedQuantity& E = s.at("F_max_eigen_N");
  EXPECT_NEAR(E.spearman_ci[0].low, -0.9494680673459491, 1e-14);
  EXPECT_NEAR(E.spearman_ci[0].high, -0.44710990450420945, 1e-14);
  EXPECT_EQ(E.spearman_ci[2].low, E.spearman[2]);
  EXPECT_NEAR(E.spearman[2], -1.0, 1e-15);
}

TEST(Summary, RefusesInconsistentRows) {
  EXPECT_THROW(summarize({row("ok", 1, 1, {1})}, 2, {0.5}), std::invalid_argument);
  EXPECT_THROW(summarize({}, 0, {1.5}), std::invalid_argument);
  const SummaryData empty = summarize({}, 3, {0.5});
  EXPECT_EQ(empty.n_completed, 0);
  EXPECT_EQ(empty.at("F_max_N").spearman.size(), 3u);
  EXPECT_EQ(empty.at("F_max_N").spearman_n, (std::vector<int64_t>{0, 0, 0}));
  ASSERT_EQ(empty.at("F_max_N").spearman_ci.size(), 3u);
  EXPECT_TRUE(std::isnan(empty.at("F_max_N").spearman_ci[0].low));
  EXPECT_TRUE(std::isnan(empty.at("F_max_N").stats.quantiles[0]));
}

// Spearman's rho by its definition, independently of summary.cc: each value's average rank
// (1 + the values below it + half the other values equal to it), then Pearson's r of the ranks
// with their own means.
double spearman_by_definition(const std::vector<double>& x, const std::vector<double>& y) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      double below = 0, equal = 0;
      for (double w : v) {
        below += w < v[i];
        equal += w == v[i];
      }
      r[i] = 1 + below + (equal - 1) / 2;
    }
    return r;
  };
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    mx += rx[i] / static_cast<double>(rx.size());
    my += ry[i] / static_cast<double>(ry.size());
  }
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// /summary/copula: the realised rank correlation of the copula's columns (here 3 of 4, in the
// copula's order) over every completed row, ok and error alike (their inputs were drawn), with
// ties, equals the definition's; the layout is carried along and n counts those rows.
TEST(Summary, CopulaRealisedRankCorrelationIsSpearmansOverTheCompletedRows) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal;
  std::vector<SampleRow> rows;
  std::vector<bool> completed;
  for (int i = 0; i < 1200; ++i) {
    const double a = normal(random), b = 0.7 * a + 0.7 * normal(random), c = -0.5 * b + normal(random);
    // rounded to give ties; parameter 1 is not in the copula
    rows.push_back(row(i % 7 == 3 ? "error" : "ok", i % 5 == 0 ? kNotEvaluated : 3000 + a, 3100, {std::round(4 * a) / 4, normal(random), c, std::round(8 * b) / 8}));
    completed.push_back(i % 11 != 5);
  }
  DesignLayout design;
  design.copula.columns = {3, 0, 2};
  design.copula.rank_correlation = {1, 0.6, -0.3, 0.6, 1, -0.2, -0.3, -0.2, 1};
  design.copula.normal_correlation = {1, 0.61, -0.31, 0.61, 1, -0.21, -0.31, -0.21, 1};
  const SummaryData s = summarize(FakeSource(rows, completed, 4), {0.5}, design);
  ASSERT_TRUE(s.copula.has_value());
  EXPECT_EQ(s.copula->layout, design.copula);
  std::vector<std::vector<double>> x(4);
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (completed[i])
      for (std::size_t j = 0; j < 4; ++j) x[j].push_back(rows[i].parameters[j]);
  EXPECT_EQ(s.copula->n, static_cast<int64_t>(x[0].size()));
  EXPECT_EQ(s.copula->n, s.n_completed);
  ASSERT_EQ(s.copula->realised_rank_correlation.size(), 9u);
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = 0; b < 3; ++b) {
      const double expected = a == b ? 1.0 : spearman_by_definition(x[design.copula.columns[a]], x[design.copula.columns[b]]);
      EXPECT_NEAR(s.copula->realised_rank_correlation[a * 3 + b], expected, 1e-12) << a << ", " << b;
    }
  EXPECT_GT(s.copula->realised_rank_correlation[1], 0.5);  // the data are correlated: not a trivial match
  // Without a copula in the design there is none in the summary.
  EXPECT_FALSE(summarize(FakeSource(rows, completed, 4), {0.5}).copula.has_value());
}

TEST(Summary, CopulaOfAConstantColumnOrTooFewRowsIsNaN) {
  DesignLayout design;
  design.copula.columns = {0, 1};
  design.copula.rank_correlation = design.copula.normal_correlation = {1, 0.5, 0.5, 1};
  const SummaryData constant = summarize({row("ok", 1, 1, {1, 5}), row("ok", 2, 2, {2, 5}), row("error", 3, 3, {3, 5})}, 2, {0.5}, design);
  ASSERT_TRUE(constant.copula.has_value());
  EXPECT_EQ(constant.copula->n, 3);
  EXPECT_EQ(constant.copula->realised_rank_correlation[0], 1.0);
  for (std::size_t k : {1, 2, 3}) EXPECT_TRUE(std::isnan(constant.copula->realised_rank_correlation[k])) << k;
  const SummaryData one = summarize({row("ok", 1, 1, {1, 5})}, 2, {0.5}, design);
  EXPECT_EQ(one.copula->n, 1);
  for (double v : one.copula->realised_rank_correlation) EXPECT_TRUE(std::isnan(v));
  design.copula.columns = {0, 2};  // a column the rows do not have
  EXPECT_THROW(summarize({row("ok", 1, 1, {1, 5})}, 2, {0.5}, design), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::io
