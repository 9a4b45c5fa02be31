// Tests of engine/io/nested_summary (/summary/nested): per outer point o (plan index % n_outer)
// the statistics of F_max_N and F_max_eigen_N over that point's rows, against a direct
// computation on synthetic rows (shuffled, with errors, non-finite values, rows from a shard's
// scattered indices and more than one block of rows), and its round trip through a results file.

#include "engine/io/nested_summary.h"

#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/io/summary.h"
#include "tests/io/results_fixtures.h"

namespace buckle::io {
namespace {

// numpy.quantile(x, p) (method 'linear') of unsorted values, written out independently.
double numpy_quantile(std::vector<double> x, double p) {
  std::sort(x.begin(), x.end());
  const double h = (static_cast<double>(x.size()) - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (h - static_cast<double>(lo)) * (x[lo + 1] - x[lo]);
}

DesignLayout nested_layout(long long points, std::size_t n_outer) {
  DesignLayout d;
  d.kind = DesignKind::nested;
  d.outer_points = points;
  d.n_outer_parameters = n_outer;
  d.n_parameters = 1;
  for (long long o = 0; o < points; ++o)
    for (std::size_t j = 0; j < n_outer; ++j) d.outer_values.push_back(100.0 * static_cast<double>(o) + static_cast<double>(j));
  return d;
}

// Rows of plan indices `indices`; F_max depends on the outer point so that mixing points shows.
std::vector<SampleRow> synthetic_rows(const std::vector<int64_t>& indices, long long points, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0, 40);
  std::vector<SampleRow> rows;
  for (int64_t i : indices) {
    SampleRow r;
    r.index = i;
    r.parameters = {static_cast<double>(i % points), noise(rng)};
    const double base = 3500 + 50.0 * static_cast<double>(i % points);
    r.status = i % 11 == 7 ? "error" : "ok";
    r.F_max_N = i % 13 == 5 ? std::numeric_limits<double>::infinity() : base + noise(rng);
    r.F_max_eigen_N = i % 3 == 0 ? kNotEvaluated : base - 200 + noise(rng);
    rows.push_back(r);
  }
  return rows;
}

void expect_matches_direct(const NestedSummary& s, const std::vector<SampleRow>& rows, long long points,
                           const std::vector<double>& levels) {
  ASSERT_EQ(s.points(), static_cast<std::size_t>(points));
  ASSERT_EQ(s.quantities.size(), 2u);
  for (long long o = 0; o < points; ++o) {
    int64_t errors = 0;
    for (const SampleRow& r : rows) errors += r.index % points == o && r.status == "error";
    EXPECT_EQ(s.n_error[static_cast<std::size_t>(o)], errors) << o;
    for (const NestedQuantity& q : s.quantities) {
      std::vector<double> x;
      for (const SampleRow& r : rows) {
        const double v = q.name == "F_max_N" ? r.F_max_N : r.F_max_eigen_N;
        if (r.index % points == o && r.status == "ok" && std::isfinite(v)) x.push_back(v);
      }
      const QuantityStats& st = q.points[static_cast<std::size_t>(o)];
      ASSERT_GE(x.size(), 3u) << q.name << " at " << o;
      EXPECT_EQ(st.count, static_cast<int64_t>(x.size())) << q.name << " at " << o;
      double mean = 0;
      for (double v : x) mean += v;
      mean /= static_cast<double>(x.size());
      double ss = 0;
      for (double v : x) ss += (v - mean) * (v - mean);
      // Sums in another order than the summary's (sorted): equal to a few ulps of 4000 N.
      EXPECT_NEAR(st.mean, mean, 1e-11) << q.name << " at " << o;
      EXPECT_NEAR(st.std, std::sqrt(ss / static_cast<double>(x.size() - 1)), 1e-9) << q.name << " at " << o;
      EXPECT_EQ(st.min, *std::min_element(x.begin(), x.end()));
      EXPECT_EQ(st.max, *std::max_element(x.begin(), x.end()));
      ASSERT_EQ(st.quantiles.size(), levels.size());
      for (std::size_t k = 0; k < levels.size(); ++k)
        EXPECT_NEAR(st.quantiles[k], numpy_quantile(x, levels[k]), 1e-9) << q.name << " at " << o << ", level " << levels[k];
    }
  }
}

TEST(NestedSummary, PerOuterPointStatisticsEqualADirectComputation) {
  const long long points = 4, inner = 1500;  // 6000 rows: three blocks of 2048
  std::vector<int64_t> indices;
  for (int64_t i = 0; i < points * inner; ++i) indices.push_back(i);
  std::mt19937_64 rng(7);
  std::shuffle(indices.begin(), indices.end(), rng);  // rows in any order (threads, MPI)
  const std::vector<SampleRow> rows = synthetic_rows(indices, points, rng);
  const std::vector<double> levels = {0.05, 0.25, 0.5, 0.75, 0.95};
  const DesignLayout design = nested_layout(points, 2);
  const SummaryData s = summarize(rows, 2, levels, design);
  ASSERT_TRUE(s.nested.has_value());
  EXPECT_EQ(s.nested->outer_values, design.outer_values);
  EXPECT_EQ(s.nested->n_outer_parameters, 2u);
  expect_matches_direct(*s.nested, rows, points, levels);
  // The per-point counts add up to the headline's.
  for (std::size_t q = 0; q < 2; ++q) {
    int64_t total = 0;
    for (const QuantityStats& st : s.nested->quantities[q].points) total += st.count;
    EXPECT_EQ(total, s.quantities[q].stats.count);
  }
  EXPECT_FALSE(summarize(rows, 2, levels).nested.has_value());  // independent design: no group
}

// A shard holds every third plan index (scattered over the outer points): each row still
// counts at its own point, found from its index, not its position.
TEST(NestedSummary, AShardsScatteredIndicesFallIntoTheirPoints) {
  const long long points = 5;
  std::vector<int64_t> indices;
  for (int64_t i = 1; i < points * 60; i += 3) indices.push_back(i);
  std::mt19937_64 rng(3);
  const std::vector<SampleRow> rows = synthetic_rows(indices, points, rng);
  const std::vector<double> levels = {0.05, 0.5, 0.95};
  const NestedSummary s =
      summarize_nested(SampleRowsSource(rows, 2), levels, nested_layout(points, 1), &describe_values);
  expect_matches_direct(s, rows, points, levels);
}

TEST(NestedSummary, RefusesALayoutThatIsNotNested) {
  const std::vector<SampleRow> none;
  DesignLayout d = nested_layout(3, 1);
  d.outer_values.pop_back();
  EXPECT_THROW(summarize_nested(SampleRowsSource(none, 1), {0.5}, d, &describe_values), std::invalid_argument);
  EXPECT_THROW(summarize_nested(SampleRowsSource(none, 1), {0.5}, DesignLayout{}, &describe_values),
               std::invalid_argument);
}

// /summary/nested is written and read back, passes check-results, and a file without it (every
// other method) has no such group and is still valid.
TEST(NestedSummary, RoundTripsThroughAResultsFile) {
  test::TempDir dir;
  const long long points = 3;
  FileLayout layout = test::test_layout(12);
  layout.optimization_capacity = 0;
  layout.optimization_variable_names.clear();
  layout.nested_outer_points = points;
  layout.nested_outer_parameters = 2;
  RootInfo root = test::test_root(12);
  root.study_kind = "nested";
  root.shard_index = 1;
  root.shard_count = 1;
  layout.sample_index = {0, 1};
  std::vector<SampleRow> rows;  // rows check-results accepts; F_max_eigen NaN at point 0
  for (int64_t i = 0; i < 12; ++i) rows.push_back(test::row_from(i, i));
  const std::string path = dir.file("nested.h5");
  const DesignLayout design = nested_layout(points, 2);
  SummaryData written;
  {
    ResultsFile f = ResultsFile::create(path, layout, root, test::test_nominal(), false);
    for (int64_t k = 0; k < 12; ++k) f.write_row(k, rows[static_cast<std::size_t>(k)]);
    f.flush();
    written = summarize(CommittedRows(f), layout.quantile_levels, design);
    f.write_summary(written);
    f.close();
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.layout().nested_outer_points, points);
  EXPECT_EQ(f.layout().nested_outer_parameters, 2);
  const SummaryData back = f.read_summary();
  ASSERT_TRUE(back.nested.has_value());
  EXPECT_EQ(back.nested->outer_values, design.outer_values);
  EXPECT_EQ(back.nested->n_error, written.nested->n_error);
  for (std::size_t q = 0; q < 2; ++q)
    for (std::size_t o = 0; o < static_cast<std::size_t>(points); ++o) {
      const QuantityStats &a = written.nested->quantities[q].points[o], &b = back.nested->quantities[q].points[o];
      auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
      EXPECT_EQ(a.count, b.count);
      EXPECT_TRUE(same(a.mean, b.mean)) << a.mean << " " << b.mean;
      EXPECT_TRUE(same(a.std, b.std)) << a.std << " " << b.std;
      EXPECT_TRUE(same(a.min, b.min)) << a.min << " " << b.min;
      EXPECT_TRUE(same(a.max, b.max)) << a.max << " " << b.max;
      for (std::size_t k = 0; k < a.quantiles.size(); ++k) EXPECT_TRUE(same(a.quantiles[k], b.quantiles[k]));
    }
  const CheckReport r = check_results_file(path);
  EXPECT_TRUE(r.ok()) << ::testing::PrintToString(r.problems);
  EXPECT_EQ(r.facts["dimensions"]["n_outer_points"], points);
  EXPECT_GT(back.nested->quantities[0].points[1].count, 0);  // F_max at point 1: ok rows 1, 7, 10

  // The outer points split /summary's rows: check-results reports points that do not add up
  // (on a copy: the file is open above).
  const std::string tampered = dir.file("nested_tampered.h5");
  std::filesystem::copy_file(path, tampered);
  {
    H5::H5File h(tampered, H5F_ACC_RDWR);
    const H5::DataSet errors = h.openDataSet("/summary/nested/n_error");
    std::vector<int64_t> e(static_cast<std::size_t>(points));
    errors.read(e.data(), H5::PredType::NATIVE_INT64);
    ++e[0];
    errors.write(e.data(), H5::PredType::NATIVE_INT64);
    const H5::DataSet counts = h.openDataSet("/summary/nested/F_max_N/count");
    std::vector<int64_t> c(static_cast<std::size_t>(points));
    counts.read(c.data(), H5::PredType::NATIVE_INT64);
    c[2] += 2;
    counts.write(c.data(), H5::PredType::NATIVE_INT64);
  }
  const std::vector<std::string> problems = check_results_file(tampered).problems;
  const int64_t n_error = written.n_error, n_fmax = written.at("F_max_N").stats.count;
  EXPECT_NE(std::find(problems.begin(), problems.end(),
                      "/summary/nested/n_error: adds up to " + std::to_string(n_error + 1) +
                          ", /summary/n_error is " + std::to_string(n_error)),
            problems.end())
      << ::testing::PrintToString(problems);
  EXPECT_NE(std::find(problems.begin(), problems.end(),
                      "/summary/nested/F_max_N/count: adds up to " + std::to_string(n_fmax + 2) +
                          ", /summary/F_max_N/count is " + std::to_string(n_fmax)),
            problems.end())
      << ::testing::PrintToString(problems);
}

}  // namespace
}  // namespace buckle::io
