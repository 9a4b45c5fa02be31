// Tests of engine/io/morris_effects: the elementary effect, mu, mu*, sigma and count against hand
// computations, the bootstrap interval against the documented resampling, the effects table of a
// design's steps (partial trajectories, rows that do not count), and the summary of rows given
// in any order (bucketed by plan index).

#include "engine/io/morris_effects.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "engine/io/summary.h"

namespace buckle::io {
namespace {

const double kNaN = kNotEvaluated;

TEST(MorrisEffects, ElementaryEffectIsTheChangeOverTheSignedStep) {
  EXPECT_EQ(elementary_effect(1.0, 3.0, +1, 0.5), 4.0);
  EXPECT_EQ(elementary_effect(1.0, 3.0, -1, 0.5), -4.0);
  EXPECT_EQ(elementary_effect(2.0, 2.0, -1, 2.0 / 3.0), 0.0);
}

// Two factors, three trajectories; factor 1 has no effect in trajectory 1.
TEST(MorrisEffects, MeasuresAreTheMeansAndStdOfTheCountedEffects) {
  const std::vector<double> effects = {1, -2, 3, kNaN, -5, 4};
  const MorrisQuantity m = morris_measures(effects, 2, 0, 1);
  ASSERT_EQ(m.mu.size(), 2u);
  EXPECT_EQ(m.count, (std::vector<int64_t>{3, 2}));
  EXPECT_DOUBLE_EQ(m.mu[0], -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.mu_star[0], 3.0);
  const double d0 = 1 + 1.0 / 3, d1 = 3 + 1.0 / 3, d2 = -5 + 1.0 / 3;
  EXPECT_DOUBLE_EQ(m.sigma[0], std::sqrt((d0 * d0 + d1 * d1 + d2 * d2) / 2));
  EXPECT_DOUBLE_EQ(m.mu[1], 1.0);
  EXPECT_DOUBLE_EQ(m.mu_star[1], 3.0);
  EXPECT_DOUBLE_EQ(m.sigma[1], std::sqrt(18.0));
  // bootstrap = 0: no intervals.
  EXPECT_TRUE(std::isnan(m.mu_star_ci[0][0]) && std::isnan(m.mu_star_ci[0][1]));
}

TEST(MorrisEffects, NoEffectGivesNaNAndOneEffectNoSigma) {
  const MorrisQuantity m = morris_measures({kNaN, 2.0, kNaN, kNaN}, 2, 100, 5);
  EXPECT_EQ(m.count, (std::vector<int64_t>{0, 1}));
  EXPECT_TRUE(std::isnan(m.mu[0]) && std::isnan(m.mu_star[0]) && std::isnan(m.sigma[0]));
  EXPECT_TRUE(std::isnan(m.mu_star_ci[0][0]));
  EXPECT_EQ(m.mu[1], 2.0);
  EXPECT_TRUE(std::isnan(m.sigma[1]));
  // Every replicate that draws trajectory 0 has mu* = 2; the others none.
  EXPECT_EQ(m.mu_star_ci[1][0], 2.0);
  EXPECT_EQ(m.mu_star_ci[1][1], 2.0);
  EXPECT_THROW(morris_measures({1.0, 2.0, 3.0}, 2, 0, 1), std::invalid_argument);
}

// numpy.quantile 'linear' of sorted values.
double linear_quantile(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

// The interval is the documented resampling: B replicates of T trajectories drawn with
// std::mt19937_64(key) mod T, mu* over the drawn effects, 2.5 % and 97.5 % quantiles.
TEST(MorrisEffects, BootstrapIntervalFollowsTheDocumentedResampling) {
  const std::size_t P = 2, T = 7;
  std::vector<double> effects;
  for (std::size_t t = 0; t < T; ++t) {
    effects.push_back(0.5 * static_cast<double>(t) - 1.0);
    effects.push_back(t == 3 ? kNaN : std::pow(-1.0, static_cast<double>(t)) * static_cast<double>(t * t));
  }
  const int64_t B = 400;
  const uint64_t key = 0x1234abcdULL;
  const MorrisQuantity m = morris_measures(effects, P, B, key);
  std::mt19937_64 draws(key);
  std::vector<std::vector<double>> rep(P);
  for (int64_t b = 0; b < B; ++b) {
    std::vector<double> sum(P, 0.0);
    std::vector<int> n(P, 0);
    for (std::size_t k = 0; k < T; ++k) {
      const std::size_t t = draws() % T;
      for (std::size_t j = 0; j < P; ++j)
        if (!std::isnan(effects[t * P + j])) sum[j] += std::abs(effects[t * P + j]), ++n[j];
    }
    for (std::size_t j = 0; j < P; ++j)
      if (n[j] > 0) rep[j].push_back(sum[j] / n[j]);
  }
  for (std::size_t j = 0; j < P; ++j) {
    std::sort(rep[j].begin(), rep[j].end());
    EXPECT_EQ(m.mu_star_ci[j][0], linear_quantile(rep[j], 0.025)) << j;
    EXPECT_EQ(m.mu_star_ci[j][1], linear_quantile(rep[j], 0.975)) << j;
    EXPECT_LT(m.mu_star_ci[j][0], m.mu_star_ci[j][1]) << j;
    // a mean of |effects| lies between their extremes
    double lo = INFINITY, hi = 0;
    for (std::size_t t = 0; t < T; ++t)
      if (!std::isnan(effects[t * P + j])) lo = std::min(lo, std::abs(effects[t * P + j])), hi = std::max(hi, std::abs(effects[t * P + j]));
    EXPECT_GE(m.mu_star_ci[j][0], lo);
    EXPECT_LE(m.mu_star_ci[j][1], hi);
  }
  // Another key, other resamples.
  const MorrisQuantity other = morris_measures(effects, P, B, key + 1);
  EXPECT_NE(other.mu_star_ci[1][0], m.mu_star_ci[1][0]);
  EXPECT_EQ(other.mu_star, m.mu_star);
}

// Trajectory t of a P = 2 design with levels 4 (Delta = 2/3): step 0 changes factor 1 upwards,
// step 1 factor 0 downwards.
DesignLayout two_factor_design(int64_t plan_samples, int64_t bootstrap = 0) {
  DesignLayout d;
  d.kind = DesignKind::morris;
  d.n_parameters = 2;
  d.morris_levels = 4;
  d.plan_samples = plan_samples;
  d.bootstrap = bootstrap;
  d.groups = plan_samples / 3;
  d.morris_steps = [](long long) { return std::vector<MorrisStep>{{1, +1}, {0, -1}}; };
  return d;
}

TEST(MorrisEffects, EffectsTableFollowsTheStepsAndDropsRowsThatDoNotCount) {
  const double delta = 2.0 / 3.0;
  // trajectory 0: f = 1, 2, 4; trajectory 1: f = 0, NaN (failed), 5; trajectory 2 partial: 7, 10
  const std::vector<double> values = {1, 2, 4, 0, kNaN, 5, 7, 10};
  const std::vector<double> e = morris_effects(values, two_factor_design(8));
  ASSERT_EQ(e.size(), 6u);
  EXPECT_DOUBLE_EQ(e[0 * 2 + 1], 1 / delta);   // step 0: factor 1, +Delta
  EXPECT_DOUBLE_EQ(e[0 * 2 + 0], -2 / delta);  // step 1: factor 0, -Delta
  EXPECT_TRUE(std::isnan(e[1 * 2 + 0]) && std::isnan(e[1 * 2 + 1]));  // both steps touch the failed row
  EXPECT_DOUBLE_EQ(e[2 * 2 + 1], 3 / delta);   // the partial trajectory's whole step
  EXPECT_TRUE(std::isnan(e[2 * 2 + 0]));
  DesignLayout no_steps = two_factor_design(8);
  no_steps.morris_steps = nullptr;
  EXPECT_THROW(morris_effects(values, no_steps), std::logic_error);
}

SampleRow row(int64_t index, double f, const char* status = "ok") {
  SampleRow r;
  r.index = index;
  r.status = status;
  r.parameters = {0.0, 0.0};
  r.F_max_N = f;
  r.F_max_eigen_N = 2 * f;
  return r;
}

// Rows in any order (a shard's or merged file's) give the summary of rows in plan order; an
// error row's effects are dropped and counted; an output never evaluated has count 0 and NaN.
TEST(MorrisEffects, SummaryBucketsRowsByPlanIndex) {
  const std::vector<double> f = {1, 2, 4, 0, 3, 5, 7, 10, 11};
  std::vector<SampleRow> in_order, shuffled;
  for (int64_t i = 0; i < 9; ++i) in_order.push_back(row(i, f[static_cast<std::size_t>(i)], i == 4 ? "error" : "ok"));
  for (int64_t i : {8, 3, 0, 5, 1, 7, 4, 2, 6}) shuffled.push_back(in_order[static_cast<std::size_t>(i)]);
  const DesignLayout d = two_factor_design(9, 50);
  const SummaryData a = summarize(in_order, 2, {0.5}, d), b = summarize(shuffled, 2, {0.5}, d);
  ASSERT_TRUE(a.morris && b.morris);
  EXPECT_EQ(a.morris->trajectories, 3);
  EXPECT_EQ(a.morris->levels, 4);
  EXPECT_EQ(a.morris->bootstrap, 50);
  ASSERT_EQ(a.morris->quantities.size(), 3u);
  for (std::size_t q = 0; q < 3; ++q) {
    const MorrisQuantity &x = a.morris->quantities[q], &y = b.morris->quantities[q];
    EXPECT_EQ(x.name, morris_quantities()[q]);
    EXPECT_EQ(x.count, y.count);
    auto same = [](double u, double v) { return u == v || (std::isnan(u) && std::isnan(v)); };
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_TRUE(same(x.mu_star[j], y.mu_star[j])) << q << " " << j;
      EXPECT_TRUE(same(x.mu_star_ci[j][0], y.mu_star_ci[j][0]) && same(x.mu_star_ci[j][1], y.mu_star_ci[j][1]))
          << q << " " << j;
    }
  }
  const MorrisQuantity& fmax = a.morris->quantities[0];
  EXPECT_EQ(fmax.count, (std::vector<int64_t>{2, 2}));  // trajectory 1 lost both effects
  const double delta = 2.0 / 3.0;
  EXPECT_DOUBLE_EQ(fmax.mu[1], (1 + 3) / delta / 2);   // trajectories 0 and 2: 2 - 1, 10 - 7 over +Delta
  EXPECT_DOUBLE_EQ(fmax.mu[0], (-2 - 1) / delta / 2);  // 4 - 2, 11 - 10 over -Delta
  const MorrisQuantity& eigen = a.morris->quantities[1];
  EXPECT_DOUBLE_EQ(eigen.mu[0], 2 * fmax.mu[0]);
  const MorrisQuantity& passive = a.morris->quantities[2];
  EXPECT_EQ(passive.count, (std::vector<int64_t>{0, 0}));
  EXPECT_TRUE(std::isnan(passive.mu_star[0]));
  // An independent design gets no Morris part.
  EXPECT_FALSE(summarize(in_order, 2, {0.5}).morris.has_value());
  // A row outside the plan is refused.
  std::vector<SampleRow> beyond = in_order;
  beyond.push_back(row(9, 1.0));
  EXPECT_THROW(summarize(beyond, 2, {0.5}, d), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::io
