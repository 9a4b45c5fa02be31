// Tests of engine/sampling/sampling (build_plan): grid order, --samples overrides, Monte Carlo
// statistics against the distributions' own moments and CDFs, Latin hypercube stratification,
// the Sobol points against SciPy's, and the independence of a sample's values from the plan size. Plan generation only: nothing
// is evaluated, so 20000-sample plans take milliseconds.

#include "engine/sampling/sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/study/distributions.h"
#include "engine/numerics/random_stream.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

// Every value of a plan in row-major order [samples x parameters], and every stream key.
std::vector<double> all_values(const SamplePlan& plan) {
  std::vector<double> v;
  for (long long i = 0; i < plan.samples; ++i) {
    const std::vector<double> r = plan.row(i);
    v.insert(v.end(), r.begin(), r.end());
  }
  return v;
}

std::vector<uint64_t> all_seeds(const SamplePlan& plan) {
  std::vector<uint64_t> v;
  for (long long i = 0; i < plan.samples; ++i) v.push_back(plan.seed(i));
  return v;
}

template <class T>
bool is_prefix(const std::vector<T>& head, const std::vector<T>& whole) {
  return head.size() <= whole.size() && std::equal(head.begin(), head.end(), whole.begin());
}

SweepParameter grid_parameter(const std::string& path, std::vector<double> values) {
  SweepParameter p;
  p.path = path;
  p.unit = "1";
  p.values = std::move(values);
  return p;
}

SweepDefinition three_parameter_grid() {
  SweepDefinition g;
  g.method = SweepMethod::grid;
  g.parameters = {grid_parameter("a", {1, 2}), grid_parameter("b", {10, 20, 30}),
                  grid_parameter("c", {100, 200, 300, 400})};
  return g;
}

TEST(GridPlan, IsTheCartesianProductWithTheLastParameterFastest) {
  const SweepDefinition g = three_parameter_grid();
  ASSERT_EQ(g.sample_count(), 24);
  const SamplePlan plan = build_plan(g, 1);
  ASSERT_EQ(plan.samples, 24);
  EXPECT_EQ(plan.names, (std::vector<std::string>{"a", "b", "c"}));
  long long i = 0;
  for (double a : g.parameters[0].values)
    for (double b : g.parameters[1].values)
      for (double c : g.parameters[2].values) {  // nested loops in the order written
        EXPECT_EQ(plan.value(i, 0), a) << i;
        EXPECT_EQ(plan.value(i, 1), b) << i;
        EXPECT_EQ(plan.value(i, 2), c) << i;
        ++i;
      }
  // Every sample has its own stream key, from (seed, index) only.
  for (long long k = 0; k < plan.samples; ++k) EXPECT_EQ(plan.seed(k), RandomStream(1, k).key());
}

TEST(GridPlan, SampleLimitTakesTheFirstPointsInPlanOrder) {
  const SweepDefinition g = three_parameter_grid();
  const SamplePlan full = build_plan(g, 3);
  const SamplePlan first5 = build_plan(g, 3, 5);
  ASSERT_EQ(first5.samples, 5);
  ASSERT_EQ(all_values(first5).size(), 15u);
  EXPECT_TRUE(is_prefix(all_values(first5), all_values(full)));
  EXPECT_TRUE(is_prefix(all_seeds(first5), all_seeds(full)));
  // A limit above the grid size does not invent points.
  EXPECT_EQ(build_plan(g, 3, 1000).samples, 24);
  // A single study is one sample whatever the limit.
  EXPECT_EQ(build_plan(SweepDefinition{}, 3, 10).samples, 1);
  // plan_size says the same without building the plan.
  for (const long long limit : {0LL, 5LL, 24LL, 1000LL}) EXPECT_EQ(plan_size(g, limit), build_plan(g, 3, limit).samples);
  EXPECT_EQ(plan_size(SweepDefinition{}, 10), 1);
}

// ---- Monte Carlo statistics ------------------------------------------------------------------

// A monte_carlo study over four parameters, one per distribution, parsed like a user's file.
std::string mc_study(const std::string& method, long long samples) {
  return "[study]\nseed = 20240611\n"
         "[sweep]\nmethod = \"" + method + "\"\nsamples = " + std::to_string(samples) + "\n"
         "[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\ndistribution = \"uniform\"\n"
         "tolerance = \"± 5 %\"\n"
         "[[sweep.parameter]]\npath = \"model.support_A.k_p_y\"\ndistribution = \"normal\"\n"
         "relative_std = 0.03\n"
         "[[sweep.parameter]]\npath = \"model.beam_youngs_modulus_Pa\"\n"
         "distribution = \"truncated_normal\"\nrelative_std = 0.01\nlow = 75.0e9\nhigh = 77.0e9\n"
         "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"lognormal\"\n"
         "relative_std = 0.5\n";
}

// CDF of a parsed distribution (closed forms; independent of quantile()).
double cdf(const DistributionSpec& d, double x) {
  switch (d.kind) {
    case Distribution::uniform: return (x - d.low) / (d.high - d.low);
    case Distribution::normal: return normal_cdf((x - d.mean) / d.std);
    case Distribution::truncated_normal: {
      const double a = normal_cdf((d.low - d.mean) / d.std), b = normal_cdf((d.high - d.mean) / d.std);
      return (normal_cdf((x - d.mean) / d.std) - a) / (b - a);
    }
    case Distribution::lognormal: return normal_cdf(std::log(x / d.median) / d.sigma_ln);
  }
  return NAN;
}

// Kurtosis E[(x - mu)^4] / sigma^4 (closed forms), for the standard error of a sample std.
double kurtosis(const DistributionSpec& d) {
  switch (d.kind) {
    case Distribution::uniform: return 1.8;
    case Distribution::normal: return 3.0;
    case Distribution::truncated_normal: return 3.0;  // bounded by the normal's for a central truncation
    case Distribution::lognormal: {
      const double s2 = d.sigma_ln * d.sigma_ln;
      return std::exp(4 * s2) + 2 * std::exp(3 * s2) + 3 * std::exp(2 * s2) - 3;
    }
  }
  return NAN;
}

std::vector<double> column(const SamplePlan& plan, size_t j) {
  std::vector<double> c(static_cast<size_t>(plan.samples));
  for (long long i = 0; i < plan.samples; ++i) c[static_cast<size_t>(i)] = plan.value(i, j);
  return c;
}

TEST(MonteCarloPlan, SampleMomentsAndDistributionsMatchTheSpecification) {
  const long long n = 20000;
  const StudyDefinition s = parse_study_text(mc_study("monte_carlo", n), "mc.toml");
  const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  ASSERT_EQ(plan.samples, n);
  ASSERT_EQ(plan.names.size(), 4u);

  // "± 5 %" of the nominal 192.4 N m/rad: uniform on [182.78, 202.02].
  const DistributionSpec& uni = s.sweep.parameters[0].distribution;
  EXPECT_EQ(uni.kind, Distribution::uniform);
  EXPECT_NEAR(uni.low, 192.4 * 0.95, 1e-12 * 192.4);
  EXPECT_NEAR(uni.high, 192.4 * 1.05, 1e-12 * 192.4);
  // Parsed distribution moments against closed forms of the study's numbers (1e-12 relative:
  // a few roundings).
  EXPECT_NEAR(distribution_mean(uni), 192.4, 1e-12 * 192.4);
  EXPECT_NEAR(distribution_std(uni), 2 * 0.05 * 192.4 / std::sqrt(12.0), 1e-12 * 5.6);
  EXPECT_NEAR(distribution_mean(s.sweep.parameters[1].distribution), 22e6, 1e-12 * 22e6);
  EXPECT_NEAR(distribution_std(s.sweep.parameters[1].distribution), 0.03 * 22e6, 1e-12 * 0.66e6);
  EXPECT_NEAR(distribution_mean(s.sweep.parameters[3].distribution), 2.0, 1e-12 * 2.0);
  EXPECT_NEAR(distribution_std(s.sweep.parameters[3].distribution), 1.0, 1e-12);

  for (size_t j = 0; j < 4; ++j) {
    const DistributionSpec& d = s.sweep.parameters[j].distribution;
    SCOPED_TRACE(plan.names[j]);
    std::vector<double> x = column(plan, j);
    double sum = 0;
    for (double v : x) sum += v;
    const double mean = sum / n;
    double ss = 0;
    for (double v : x) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / (n - 1));
    const double mu = distribution_mean(d), sigma = distribution_std(d);
    // Five standard errors: se(mean) = sigma / sqrt(n), se(std) = sigma sqrt((kurtosis - 1) /
    // (4 n)) (delta method). A correct sampler exceeds 5 se with probability ~6e-7 per check
    // (over seeds; with the fixed seed the outcome is fixed); a wrong scale (e.g. variance for
    // std, a tolerance taken as absolute) or a shifted centre is many se off at n = 20000
    // (se(mean) = 0.7 % of sigma).
    EXPECT_NEAR(mean, mu, 5 * sigma / std::sqrt(static_cast<double>(n)));
    EXPECT_NEAR(sd, sigma, 5 * sigma * std::sqrt((kurtosis(d) - 1) / (4.0 * n)));
    // The whole distribution: Kolmogorov-Smirnov distance to the specified CDF below the 0.1 %
    // critical value 1.949 / sqrt(n) (asymptotic Kolmogorov distribution).
    std::sort(x.begin(), x.end());
    double D = 0;
    for (long long i = 0; i < n; ++i) {
      const double F = cdf(d, x[static_cast<size_t>(i)]);
      D = std::max({D, F - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - F});
    }
    EXPECT_LT(D, 1.949 / std::sqrt(static_cast<double>(n)));
    // Support: uniform and truncated values inside their bounds, lognormal positive.
    if (d.kind == Distribution::uniform || d.kind == Distribution::truncated_normal) {
      EXPECT_GE(x.front(), d.low);
      EXPECT_LE(x.back(), d.high);
    }
    if (d.kind == Distribution::lognormal) {
      EXPECT_GT(x.front(), 0.0);
    }
  }
}

// Sample i's values come from stream (seed, i) alone: the first N samples of a larger plan are
// the same numbers, bit for bit, whether the count comes from the file or from --samples.
TEST(MonteCarloPlan, ValuesOfASampleDoNotDependOnTheSampleCount) {
  const StudyDefinition big = parse_study_text(mc_study("monte_carlo", 1000), "mc.toml");
  const StudyDefinition small = parse_study_text(mc_study("monte_carlo", 37), "mc.toml");
  const SamplePlan a = build_plan(big.sweep, 5);
  const SamplePlan b = build_plan(small.sweep, 5);
  const SamplePlan c = build_plan(big.sweep, 5, 37);  // --samples 37
  ASSERT_EQ(b.samples, 37);
  ASSERT_EQ(c.samples, 37);
  EXPECT_TRUE(is_prefix(all_values(b), all_values(a)));
  EXPECT_EQ(all_values(b), all_values(c));
  EXPECT_TRUE(is_prefix(all_seeds(b), all_seeds(a)));
  // --samples above the file's count extends the same sequence.
  const SamplePlan d = build_plan(small.sweep, 5, 1000);
  EXPECT_EQ(all_values(d), all_values(a));
  // A different seed changes the values.
  EXPECT_NE(all_values(build_plan(big.sweep, 6)), all_values(a));
}

// A Monte Carlo or grid plan computes a sample's values when asked (sampling.h, Memory): a
// plan of the largest allowed sample count holds nothing per sample, value() and row() agree,
// and an index outside the plan is refused rather than read out of bounds.
TEST(MonteCarloPlan, StoresNothingPerSampleAndComputesValuesOnDemand) {
  const StudyDefinition s = parse_study_text(mc_study("monte_carlo", 1000), "mc.toml");
  const SamplePlan huge = build_plan(s.sweep, 5, SweepDefinition::kMaxSamples);
  ASSERT_EQ(huge.samples, SweepDefinition::kMaxSamples);
  EXPECT_EQ(huge.stored_values(), 0u);
  const SamplePlan small = build_plan(s.sweep, 5);
  for (long long i : {0LL, 1LL, 999LL, SweepDefinition::kMaxSamples - 1}) {
    const std::vector<double> r = huge.row(i);
    ASSERT_EQ(r.size(), huge.names.size());
    for (size_t j = 0; j < r.size(); ++j) EXPECT_EQ(huge.value(i, j), r[j]) << i << " " << j;
    if (i < small.samples) {
      EXPECT_EQ(small.row(i), r) << i;
    }
  }
  EXPECT_THROW(huge.value(SweepDefinition::kMaxSamples, 0), std::out_of_range);
  EXPECT_THROW(huge.value(0, huge.names.size()), std::out_of_range);
  EXPECT_THROW(small.value(-1, 0), std::out_of_range);
  EXPECT_EQ(build_plan(three_parameter_grid(), 3).stored_values(), 0u);
  // A Latin hypercube keeps its values: its permutations couple all samples.
  const StudyDefinition l = parse_study_text(mc_study("latin_hypercube", 50), "lhs.toml");
  EXPECT_EQ(build_plan(l.sweep, 5).stored_values(), 50 * l.sweep.parameters.size());
}

// ---- Latin hypercube -------------------------------------------------------------------------

// For n samples, each parameter has exactly one value in each of the n equal-probability strata
// [k/n, (k+1)/n) of its distribution: floor(n F(x)) is a permutation of 0 .. n-1. F(x) is the
// closed-form CDF; it reproduces the stratified u to ~1e-15, so a value would be misfiled only if
// it lay within ~1e-12 of a stratum boundary (probability ~1e-12 per value).
void expect_stratified(const StudyDefinition& s, const SamplePlan& plan) {
  const long long n = plan.samples;
  for (size_t j = 0; j < plan.names.size(); ++j) {
    std::vector<int> hits(static_cast<size_t>(n), 0);
    for (long long i = 0; i < n; ++i) {
      const double F = cdf(s.sweep.parameters[j].distribution, plan.value(i, j));
      const long long k = static_cast<long long>(std::floor(F * static_cast<double>(n)));
      ASSERT_GE(k, 0);
      ASSERT_LT(k, n);
      ++hits[static_cast<size_t>(k)];
    }
    EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), n) << plan.names[j] << ": not one value per stratum";
  }
}

TEST(LatinHypercubePlan, EveryParameterHasOneValueInEveryStratum) {
  for (long long n : {1LL, 2LL, 7LL, 97LL, 1000LL}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const StudyDefinition s = parse_study_text(mc_study("latin_hypercube", n), "lhs.toml");
    const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
    ASSERT_EQ(plan.samples, n);
    expect_stratified(s, plan);
  }
}

TEST(LatinHypercubePlan, SampleLimitIsAFreshHypercubeAndPlansAreReproducible) {
  const StudyDefinition s = parse_study_text(mc_study("latin_hypercube", 200), "lhs.toml");
  const SamplePlan limited = build_plan(s.sweep, 9, 13);  // --samples 13: stratified for 13
  ASSERT_EQ(limited.samples, 13);
  expect_stratified(s, limited);
  EXPECT_EQ(all_values(build_plan(s.sweep, 9)), all_values(build_plan(s.sweep, 9)));
  // The permutations differ between parameters (else the columns would be rank-correlated 1):
  // for n = 200 two independent permutations coincide with probability 1/200!.
  const SamplePlan plan = build_plan(s.sweep, 9);
  std::vector<long long> r0, r1;
  for (long long i = 0; i < plan.samples; ++i) {
    r0.push_back(static_cast<long long>(cdf(s.sweep.parameters[0].distribution, plan.value(i, 0)) * 200));
    r1.push_back(static_cast<long long>(cdf(s.sweep.parameters[1].distribution, plan.value(i, 1)) * 200));
  }
  EXPECT_NE(r0, r1);
}

// ---- Sobol sequence --------------------------------------------------------------------------

// A sobol_sequence sweep over `dims` uniform (0, 1) parameters: its values are the points' u.
SweepDefinition unit_sobol(size_t dims, long long samples) {
  SweepDefinition d;
  d.method = SweepMethod::sobol_sequence;
  d.samples = samples;
  // Default distribution: uniform on [0, 1], quantile(u) = u exactly; names do not matter.
  for (size_t j = 0; j < dims; ++j) d.parameters.push_back(grid_parameter("u", {}));
  return d;
}

// Points 1..8 of the unscrambled sequence (point 0 is all zeros and is skipped), from
//   /usr/bin/python3 -c "from scipy.stats import qmc; print(qmc.Sobol(d=3, scramble=False).random(9))"
// (SciPy 1.10.1; both it and Boost use Joe and Kuo's new-joe-kuo-6.21201 direction numbers).
// Dyadic rationals: the comparison is exact.
TEST(SobolPlan, PointsAreSciPysUnscrambledSobolAfterTheZeroPoint) {
  const double scipy[9][3] = {{0., 0., 0.},           {0.5, 0.5, 0.5},       {0.75, 0.25, 0.25},
                              {0.25, 0.75, 0.75},     {0.375, 0.375, 0.625}, {0.875, 0.875, 0.125},
                              {0.625, 0.125, 0.875},  {0.125, 0.625, 0.375}, {0.1875, 0.3125, 0.9375}};
  const SamplePlan plan = build_plan(unit_sobol(3, 8), 1);
  ASSERT_EQ(plan.samples, 8);
  for (long long i = 0; i < 8; ++i) {
    for (size_t j = 0; j < 3; ++j) EXPECT_EQ(plan.value(i, j), scipy[i + 1][j]) << "sample " << i << ", dim " << j;
    EXPECT_EQ(plan.row(i), std::vector<double>(scipy[i + 1], scipy[i + 1] + 3)) << "sample " << i;
  }
  EXPECT_EQ(plan.stored_values(), 0u);
}

// Sample i is point i + 1 whatever the sample count, the --samples limit, the study seed or the
// order the values are asked for; the sample's own stream still follows the study seed.
TEST(SobolPlan, ValuesDependOnTheSampleIndexOnly) {
  const SamplePlan small = build_plan(unit_sobol(5, 37), 3);
  const SamplePlan big = build_plan(unit_sobol(5, 1000), 3);
  const SamplePlan limited = build_plan(unit_sobol(5, 1000), 3, 37);  // --samples 37
  const SamplePlan reseeded = build_plan(unit_sobol(5, 1000), 4);
  ASSERT_EQ(limited.samples, 37);
  EXPECT_TRUE(is_prefix(all_values(small), all_values(big)));
  EXPECT_EQ(all_values(limited), all_values(small));
  EXPECT_EQ(all_values(reseeded), all_values(big));
  EXPECT_EQ(all_values(build_plan(unit_sobol(5, 37), 3, 1000)), all_values(big));  // --samples above
  // Backwards, one value at a time, equals forwards by rows.
  std::vector<double> backwards(static_cast<size_t>(big.samples) * 5);
  for (long long i = big.samples; i-- > 0;)
    for (size_t j = 5; j-- > 0;) backwards[static_cast<size_t>(i) * 5 + j] = big.value(i, j);
  EXPECT_EQ(backwards, all_values(big));
  // The stream keys are the Monte Carlo ones: RandomStream(study seed, i).
  for (long long i : {0LL, 1LL, 999LL}) EXPECT_EQ(big.seed(i), RandomStream(3, static_cast<uint64_t>(i)).key());
  EXPECT_NE(all_seeds(reseeded), all_seeds(big));
  // Every coordinate lies in (0, 1): no point but the skipped first has a zero coordinate.
  for (double u : all_values(big)) {
    EXPECT_GT(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
  EXPECT_THROW(big.value(1000, 0), std::out_of_range);
  EXPECT_THROW(big.value(0, 5), std::out_of_range);
}

// u goes through each parameter's inverse CDF as for monte_carlo: the values of a parsed study
// are quantile(distribution_j, u_ij) with u_ij from a plan of uniform (0, 1) parameters.
TEST(SobolPlan, MapsThePointsThroughTheInverseCdfs) {
  const StudyDefinition s = parse_study_text(mc_study("sobol_sequence", 256), "sobol.toml");
  ASSERT_EQ(s.sweep.method, SweepMethod::sobol_sequence);
  const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  const SamplePlan unit = build_plan(unit_sobol(s.sweep.parameters.size(), 256), 1);
  ASSERT_EQ(plan.samples, 256);
  for (long long i = 0; i < plan.samples; ++i)
    for (size_t j = 0; j < plan.names.size(); ++j) {
      const double x = plan.value(i, j);
      EXPECT_TRUE(std::isfinite(x)) << i << " " << j;
      EXPECT_EQ(x, quantile(s.sweep.parameters[j].distribution, unit.value(i, j))) << i << " " << j;
    }
}

// At N = 1024 a uniform parameter's sample mean is within 0.1 standard errors of a pseudo-random
// mean (1/sqrt(12 N) = 0.0090) in every dimension: each one-dimensional projection of the first
// 2^10 points is the set {k / 1024}; with point 1024 in place of point 0 the error is below
// 1/2048. A pseudo-random mean stays that close with probability about 0.08 per dimension.
TEST(SobolPlan, UniformMeansConvergeFasterThanPseudoRandom) {
  const long long n = 1024;
  const double mc_error = 1.0 / std::sqrt(12.0 * static_cast<double>(n));
  const SamplePlan plan = build_plan(unit_sobol(8, n), 1);
  for (size_t j = 0; j < 8; ++j) {
    double sum = 0;
    for (long long i = 0; i < n; ++i) sum += plan.value(i, j);
    const double error = std::fabs(sum / static_cast<double>(n) - 0.5);
    EXPECT_LT(error, 0.1 * mc_error) << "dimension " << j;
    EXPECT_LE(error, 1.0 / 2048) << "dimension " << j;
  }
}

// Boost's table has kMaxSobolDimensions dimensions; the parser refuses more
// (tests/study/sweep_parser_test.cc), the plan too.
TEST(SobolPlan, TakesUpToBoostsDimensionCount) {
  const auto P = static_cast<size_t>(SweepDefinition::kMaxSobolDimensions);
  const SamplePlan widest = build_plan(unit_sobol(P, 2), 1);
  EXPECT_EQ(widest.value(0, P - 1), 0.5);  // point 1 is (1/2, ..., 1/2)
  EXPECT_THROW(build_plan(unit_sobol(P + 1, 2), 1), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::study

namespace buckle::study {
namespace {

// A nested study: outer f_c (3 values) x load.end_N (2 values), inner 3 tolerances.
std::string nested_study(long long inner) {
  return "[study]\nseed = 11\n[sweep]\nmethod = \"nested\"\nsamples = " + std::to_string(inner) +
         "\n[[sweep.outer]]\npath = \"controller.highpass_cutoff_Hz\"\nvalues = [100.0, 200.0, 400.0]\n"
         "[[sweep.outer]]\npath = \"load.end_N\"\nvalues = [4500.0, 5000.0]\n"
         "[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\ntolerance = \"± 10 %\"\n"
         "[[sweep.parameter]]\npath = \"model.support_A.k_p_y\"\ndistribution = \"normal\"\nrelative_std = 0.03\n"
         "[[sweep.parameter]]\npath = \"model.beam_radius_m\"\ndistribution = \"lognormal\"\nrelative_std = 0.01\n";
}

// The same inner parameters as a monte_carlo study with the same seed.
std::string inner_as_monte_carlo(long long n) {
  std::string t = nested_study(n);
  t.replace(t.find("\"nested\""), 8, "\"monte_carlo\"");
  const auto first = t.find("[[sweep.outer]]"), end = t.find("[[sweep.parameter]]");
  return t.erase(first, end - first);
}

// Plan index i = k * 6 + o; the columns are the outer point's values (grid order, load.end_N
// fastest), then monte_carlo row k of the same seed: the inner values are common to every outer
// point (common random numbers) and seed(i) is the inner sample's stream key.
TEST(NestedPlan, InnerValuesAreTheMonteCarloRowsOfTheSameSeedAtEveryOuterPoint) {
  const long long inner = 25;
  const StudyDefinition s = parse_study_text(nested_study(inner), "nested.toml");
  const StudyDefinition mc = parse_study_text(inner_as_monte_carlo(inner), "mc.toml");
  const SamplePlan plan = build_plan(s.sweep, 11), reference = build_plan(mc.sweep, 11);
  ASSERT_EQ(plan.samples, inner * 6);
  EXPECT_EQ(plan.names, (std::vector<std::string>{"controller.highpass_cutoff_Hz", "load.end_N",
                                                  "model.support_A.k_r_y", "model.support_A.k_p_y",
                                                  "model.beam_radius_m"}));
  EXPECT_EQ(plan.units.at(0), "Hz");
  const double fc[] = {100, 100, 200, 200, 400, 400}, end[] = {4500, 5000, 4500, 5000, 4500, 5000};
  for (long long i = 0; i < plan.samples; ++i) {
    const long long k = i / 6, o = i % 6;
    const std::vector<double> row = plan.row(i), mc_row = reference.row(k);
    ASSERT_EQ(row.size(), 5u);
    EXPECT_EQ(row[0], fc[o]) << i;
    EXPECT_EQ(row[1], end[o]) << i;
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(row[2 + j], mc_row[j]) << "sample " << i << ", inner " << j;  // bit for bit
      EXPECT_EQ(plan.value(i, 2 + j), row[2 + j]) << i;
    }
    EXPECT_EQ(plan.value(i, 0), row[0]);
    EXPECT_EQ(plan.seed(i), reference.seed(k)) << i;
    EXPECT_EQ(plan.seed(i), RandomStream(11, static_cast<uint64_t>(k)).key()) << i;
  }
  // Not one constant row: the inner values differ between inner samples.
  EXPECT_NE(plan.row(0)[2], plan.row(6)[2]);
  EXPECT_EQ(plan.stored_values(), 0u);
}

// --samples N keeps the first N plan rows: every outer point with the first inner samples.
TEST(NestedPlan, SampleLimitKeepsTheFirstPlanRows) {
  const StudyDefinition s = parse_study_text(nested_study(25), "nested.toml");
  const SamplePlan full = build_plan(s.sweep, 11), part = build_plan(s.sweep, 11, 14);
  EXPECT_EQ(plan_size(s.sweep, 14), 14);
  EXPECT_EQ(plan_size(s.sweep, 0), 150);
  ASSERT_EQ(part.samples, 14);
  for (long long i = 0; i < part.samples; ++i) {
    EXPECT_EQ(part.row(i), full.row(i)) << i;
    EXPECT_EQ(part.seed(i), full.seed(i)) << i;
  }
  EXPECT_THROW(part.value(14, 0), std::out_of_range);
}

// design_layout(): what /summary needs (io/design_layout.h).
TEST(NestedPlan, DesignLayoutNamesTheOuterGrid) {
  const StudyDefinition s = parse_study_text(nested_study(4), "nested.toml");
  const io::DesignLayout d = build_plan(s.sweep, 11).design_layout();
  EXPECT_EQ(d.kind, io::DesignKind::nested);
  EXPECT_EQ(d.n_outer_parameters, 2u);
  EXPECT_EQ(d.n_parameters, 3u);
  EXPECT_EQ(d.outer_points, 6);
  EXPECT_EQ(d.groups, 4);
  EXPECT_EQ(d.seed, 11u);
  EXPECT_EQ(d.outer_values, (std::vector<double>{100, 4500, 100, 5000, 200, 4500, 200, 5000, 400, 4500, 400, 5000}));
  const StudyDefinition mc = parse_study_text(inner_as_monte_carlo(4), "mc.toml");
  EXPECT_EQ(build_plan(mc.sweep, 11).design_layout().kind, io::DesignKind::independent);
}

}  // namespace
}  // namespace buckle::study
