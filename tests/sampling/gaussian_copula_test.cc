// Tests of engine/sampling/gaussian_copula (and its use by build_plan): the transform of one
// sample against its closed form, the rank correlation 2,000-sample Monte Carlo, Latin
// hypercube and Sobol-sequence plans realise against the requested one, the marginals kept
// (Kolmogorov-Smirnov), the other columns untouched, and a sample's values independent of how
// they are asked for. Plans only: nothing is evaluated.

#include "engine/sampling/gaussian_copula.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "engine/sampling/sampling.h"
#include "engine/study/distributions.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

// A sweep over four parameters of four distributions; the copula couples `coupled` (paths)
// with the rank correlation `matrix` (TOML text).
std::string copula_study(const std::string& method, long long samples, const std::string& coupled,
                         const std::string& matrix) {
  return "[study]\nseed = 77\n"
         "[sweep]\nmethod = \"" + method + "\"\nsamples = " + std::to_string(samples) + "\n"
         "[[sweep.parameter]]\npath = \"model.support_A.k_r_y\"\ndistribution = \"normal\"\nrelative_std = 0.1\n"
         "[[sweep.parameter]]\npath = \"imperfection.force_N\"\ndistribution = \"lognormal\"\nrelative_std = 0.5\n"
         "[[sweep.parameter]]\npath = \"model.support_B.k_r_y\"\ndistribution = \"uniform\"\ntolerance = \"± 10 %\"\n"
         "[[sweep.parameter]]\npath = \"model.beam_youngs_modulus_Pa\"\ndistribution = \"truncated_normal\"\n"
         "relative_std = 0.02\nlow = 74.0e9\nhigh = 77.0e9\n"
         "[sweep.copula]\nparameters = [" + coupled + "]\nrank_correlation = " + matrix + "\n";
}
const std::string kAB = "\"model.support_A.k_r_y\", \"model.support_B.k_r_y\"";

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

std::vector<double> column(const SamplePlan& plan, size_t j) {
  std::vector<double> c;
  for (long long i = 0; i < plan.samples; ++i) c.push_back(plan.row(i)[j]);
  return c;
}

// Spearman's rho of two columns without ties (continuous draws): the Pearson correlation of
// their ranks 0 .. n-1, written out here independently of io/summary.
double spearman_without_ties(const std::vector<double>& x, const std::vector<double>& y) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<size_t> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k);
    return r;
  };
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size()), m = (n - 1) / 2;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - m) * (ry[i] - m);
    sxx += (rx[i] - m) * (rx[i] - m);
    syy += (ry[i] - m) * (ry[i] - m);
  }
  return sxy / std::sqrt(sxx * syy);
}

// Kolmogorov-Smirnov distance of a column to its distribution's CDF.
double ks_distance(std::vector<double> x, const DistributionSpec& d) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double D = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double F = cdf(d, x[i]);
    D = std::max({D, F - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - F});
  }
  return D;
}

// The plan of `text` realises the rank correlations `expected` (columns a, b, value) within
// +-0.05 and keeps every marginal: the Kolmogorov-Smirnov distance of each column below the
// 0.1 % critical value 1.949 / sqrt(n) (asymptotic Kolmogorov distribution). For n = 2000 the
// standard error of a realised rho_S = 0.8 is (1 - 0.8^2) sqrt(1.06 / n) = 0.008, so +-0.05 is
// six of them; without the copula the coupled columns' rho is ~0 +- 0.023.
struct Expected {
  size_t a, b;
  double rho;
};
void expect_realised(const std::string& text, const std::vector<Expected>& expected) {
  const StudyDefinition s = parse_study_text(text, "copula.toml");
  ASSERT_TRUE(s.sweep.copula.has_value());
  const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
  ASSERT_EQ(plan.samples, 2000);
  std::vector<std::vector<double>> columns;
  for (size_t j = 0; j < plan.names.size(); ++j) columns.push_back(column(plan, j));
  for (const Expected& e : expected) {
    SCOPED_TRACE(plan.names[e.a] + " with " + plan.names[e.b]);
    EXPECT_NEAR(spearman_without_ties(columns[e.a], columns[e.b]), e.rho, 0.05);
  }
  for (size_t j = 0; j < plan.names.size(); ++j) {
    SCOPED_TRACE(plan.names[j]);
    EXPECT_LT(ks_distance(columns[j], s.sweep.parameters[j].distribution), 1.949 / std::sqrt(2000.0));
  }
}

TEST(GaussianCopula, TransformsOneSampleAsItsClosedForm) {
  // k = 2: L = [[1, 0], [r, sqrt(1 - r^2)]], so u'_0 = Phi(z_0) = u_0 and
  // u'_1 = Phi(r z_0 + sqrt(1 - r^2) z_1); parameter 1 (not in the copula) is untouched.
  CopulaSpec spec;
  spec.columns = {2, 0};
  const double r = 0.6;
  spec.rank_correlation = {1, 0.5, 0.5, 1};  // only carried along
  spec.normal_correlation = {1, r, r, 1};
  const GaussianCopula c(spec);
  EXPECT_NEAR(c.cholesky(1, 0), r, 1e-15);
  EXPECT_NEAR(c.cholesky(1, 1), std::sqrt(1 - r * r), 1e-15);
  EXPECT_EQ(c.cholesky(0, 1), 0.0);
  EXPECT_TRUE(c.has_parameter(0));
  EXPECT_FALSE(c.has_parameter(1));
  EXPECT_TRUE(c.has_parameter(2));
  std::vector<double> u = {0.3, 0.123, 0.9};
  c.apply(u);
  const double z0 = normal_quantile(0.9), z1 = normal_quantile(0.3);  // in the copula's order 2, 0
  EXPECT_NEAR(u[2], 0.9, 1e-15);
  EXPECT_NEAR(u[0], normal_cdf(r * z0 + std::sqrt(1 - r * r) * z1), 1e-15);
  EXPECT_EQ(u[1], 0.123);
  // Far in the tails u' stays inside the range of a stream's uniforms, never 0 or 1.
  std::vector<double> extreme = {1 - 0x1.0p-53, 0.5, 1 - 0x1.0p-53};
  const GaussianCopula strong([&] {
    CopulaSpec s = spec;
    s.normal_correlation = {1, 0.999, 0.999, 1};
    return s;
  }());
  strong.apply(extreme);
  EXPECT_GT(extreme[0], 0.0);
  EXPECT_LE(extreme[0], 1 - 0x1.0p-53);
  EXPECT_LE(extreme[2], 1 - 0x1.0p-53);
  // A matrix that is not positive definite is refused.
  CopulaSpec bad = spec;
  bad.normal_correlation = {1, 1.5, 1.5, 1};
  EXPECT_THROW(GaussianCopula{bad}, std::invalid_argument);
}

TEST(GaussianCopula, MonteCarloRealisesTheRankCorrelationAndKeepsTheMarginals) {
  expect_realised(copula_study("monte_carlo", 2000, kAB, "[[1.0, 0.8], [0.8, 1.0]]"), {{0, 2, 0.8}, {0, 1, 0.0}, {1, 2, 0.0}, {0, 3, 0.0}});
  // Three parameters, negative correlations among them.
  expect_realised(copula_study("monte_carlo", 2000,
                               kAB + ", \"model.beam_youngs_modulus_Pa\"",
                               "[[1.0, -0.5, 0.3], [-0.5, 1.0, -0.6], [0.3, -0.6, 1.0]]"),
                  {{0, 2, -0.5}, {0, 3, 0.3}, {2, 3, -0.6}, {0, 1, 0.0}});
}

TEST(GaussianCopula, LatinHypercubeAndSobolSequenceRealiseItToo) {
  expect_realised(copula_study("latin_hypercube", 2000, kAB, "[[1.0, 0.8], [0.8, 1.0]]"), {{0, 2, 0.8}, {1, 2, 0.0}});
  expect_realised(copula_study("sobol_sequence", 2000, kAB, "[[1.0, -0.7], [-0.7, 1.0]]"), {{0, 2, -0.7}, {1, 2, 0.0}});
}

// The columns outside the copula are the plan's without a copula, bit for bit; a Latin
// hypercube keeps their strata.
TEST(GaussianCopula, OtherColumnsAreThoseOfThePlanWithoutIt) {
  for (const char* method : {"monte_carlo", "latin_hypercube", "sobol_sequence"}) {
    SCOPED_TRACE(method);
    StudyDefinition s = parse_study_text(copula_study(method, 300, kAB, "[[1.0, 0.8], [0.8, 1.0]]"), "c.toml");
    const SamplePlan with = build_plan(s.sweep, 77);
    s.sweep.copula.reset();
    const SamplePlan without = build_plan(s.sweep, 77);
    for (long long i = 0; i < 300; ++i) {
      EXPECT_EQ(with.row(i)[1], without.row(i)[1]) << i;
      EXPECT_EQ(with.row(i)[3], without.row(i)[3]) << i;
    }
    EXPECT_NE(column(with, 2), column(without, 2));  // the second copula column is the dependent one
  }
}

// value(i, j) of a copula column is row(i)[j] (it needs the sample's whole u vector), and a
// Monte Carlo sample's values do not depend on the plan's size (--samples) or on the order in
// which samples are asked for.
TEST(GaussianCopula, ValuesDependOnTheSampleAloneAndValueIsRow) {
  for (const char* method : {"monte_carlo", "latin_hypercube", "sobol_sequence"}) {
    SCOPED_TRACE(method);
    const StudyDefinition s = parse_study_text(copula_study(method, 200, kAB, "[[1.0, 0.8], [0.8, 1.0]]"), "c.toml");
    const SamplePlan plan = build_plan(s.sweep, 77);
    for (long long i = 199; i >= 0; --i)
      for (size_t j = 0; j < 4; ++j) EXPECT_EQ(plan.value(i, j), plan.row(i)[j]) << i << ", " << j;
    if (std::string(method) == "latin_hypercube") continue;  // --samples N: a fresh hypercube
    const SamplePlan first = build_plan(s.sweep, 77, 37);
    for (long long i = 0; i < 37; ++i) EXPECT_EQ(first.row(i), plan.row(i)) << i;
  }
}

// What /summary/copula is told of the plan: the copula's file columns and both matrices; a plan
// without a copula says none.
TEST(GaussianCopula, DesignLayoutCarriesTheColumnsAndMatrices) {
  StudyDefinition s = parse_study_text(copula_study("monte_carlo", 10, "\"model.support_B.k_r_y\", \"model.support_A.k_r_y\"",
                                                    "[[1.0, 0.25], [0.25, 1.0]]"),
                                       "c.toml");
  const io::CopulaLayout c = build_plan(s.sweep, 77).design_layout().copula;
  EXPECT_EQ(c.columns, (std::vector<size_t>{2, 0}));
  EXPECT_EQ(c.rank_correlation, (std::vector<double>{1, 0.25, 0.25, 1}));
  const double R = 2 * std::sin(std::numbers::pi * 0.25 / 6);
  EXPECT_EQ(c.normal_correlation, (std::vector<double>{1, R, R, 1}));
  s.sweep.copula.reset();
  EXPECT_FALSE(build_plan(s.sweep, 77).design_layout().copula.present());
}

}  // namespace
}  // namespace buckle::study
