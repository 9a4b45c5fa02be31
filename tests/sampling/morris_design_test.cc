// Tests of engine/sampling/morris_design (method "morris"): the trajectories' structure (one
// factor per step by exactly Delta, every factor once, levels on the grid, reproducible from the
// seed), the values through the inverse CDFs, --samples, and /summary/morris of functions
// evaluated on the plan's rows against closed forms (io::summarize with plan.design_layout()).

#include "engine/sampling/morris_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "engine/io/summary.h"
#include "engine/sampling/sampling.h"
#include "engine/study/distributions.h"
#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

SweepParameter uniform(const std::string& path, double low, double high) {
  SweepParameter p;
  p.path = path;
  p.unit = "1";
  p.distribution.kind = Distribution::uniform;
  p.distribution.low = low;
  p.distribution.high = high;
  return p;
}

SweepDefinition morris_sweep(long long r, int levels, std::vector<SweepParameter> parameters) {
  SweepDefinition d;
  d.method = SweepMethod::morris;
  d.samples = r;
  d.morris_levels = levels;
  d.bootstrap = 200;
  d.parameters = std::move(parameters);
  return d;
}

SweepDefinition unit_cube(long long r, int levels, std::size_t P) {
  std::vector<SweepParameter> ps;
  for (std::size_t j = 0; j < P; ++j) ps.push_back(uniform("p" + std::to_string(j), 0.0, 1.0));
  return morris_sweep(r, levels, ps);
}

TEST(MorrisDesign, StepIsHalfTheLevelsOverTheirIntervals) {
  EXPECT_DOUBLE_EQ((MorrisDesign{3, 4, 1}.delta()), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ((MorrisDesign{3, 6, 1}.delta()), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ((MorrisDesign{3, 2, 1}.delta()), 1.0);
}

// Every step changes exactly one factor, by exactly +-Delta in v; each factor changes exactly
// once per trajectory; every v is on the grid {0, 1/(p-1), .., 1}; the steps the design reports
// are those of the points.
TEST(MorrisDesign, TrajectoriesChangeEachFactorOnceByDelta) {
  for (int p : {2, 4, 6, 10}) {
    const std::size_t P = 6;
    const MorrisDesign d{P, p, 20240611};
    const double delta = d.delta();
    std::set<int> base_levels;
    for (long long t = 0; t < 40; ++t) {
      std::vector<int> changes(P, 0);
      const std::vector<io::MorrisStep> steps = d.steps(t);
      ASSERT_EQ(steps.size(), P);
      for (std::size_t s = 0; s <= P; ++s) {
        const std::vector<double> v = d.point(t * static_cast<long long>(P + 1) + static_cast<long long>(s));
        for (double x : v) {
          const double k = x * (p - 1);
          EXPECT_EQ(k, std::round(k)) << "p " << p << " t " << t << ": v = " << x << " is not on the grid";
          EXPECT_GE(x, 0.0);
          EXPECT_LE(x, 1.0);
        }
        if (s == 0) {
          for (double x : v) base_levels.insert(static_cast<int>(std::round(x * (p - 1))));
          continue;
        }
        const std::vector<double> before = d.point(t * static_cast<long long>(P + 1) + static_cast<long long>(s) - 1);
        int changed = 0;
        for (std::size_t j = 0; j < P; ++j) {
          if (v[j] == before[j]) continue;
          ++changed;
          ++changes[j];
          EXPECT_NEAR(std::abs(v[j] - before[j]), delta, 1e-15) << "p " << p;  // k / (p-1) rounding
          EXPECT_EQ(steps[s - 1].factor, j);
          EXPECT_EQ(steps[s - 1].direction, v[j] > before[j] ? 1 : -1);
        }
        EXPECT_EQ(changed, 1) << "p " << p << " trajectory " << t << " step " << s;
      }
      EXPECT_EQ(changes, std::vector<int>(P, 1)) << "p " << p << " trajectory " << t;
    }
    // The points of 40 trajectories reach both ends of the grid.
    EXPECT_EQ(*base_levels.begin(), 0);
    EXPECT_EQ(*base_levels.rbegin(), p - 1);
  }
}

TEST(MorrisDesign, SameSeedSamePlanOtherSeedOtherPlan) {
  const SweepDefinition s = unit_cube(10, 4, 5);
  const SamplePlan a = build_plan(s, 7), b = build_plan(s, 7), c = build_plan(s, 8);
  ASSERT_EQ(a.samples, 60);
  EXPECT_EQ(a.stored_values(), 0u);
  bool differs = false;
  for (long long i = 0; i < a.samples; ++i) {
    EXPECT_EQ(a.row(i), b.row(i)) << i;
    differs = differs || a.row(i) != c.row(i);
    for (std::size_t j = 0; j < 5; ++j) EXPECT_EQ(a.value(i, j), a.row(i)[j]);
  }
  EXPECT_TRUE(differs);
}

// A value is the inverse CDF at the centre of the level's bin, u = (v (p - 1) + 1/2) / p; for a
// uniform(low, high) that is low + (high - low) u, finite also for a normal.
TEST(MorrisDesign, ValuesAreTheInverseCdfAtTheBinCentres) {
  SweepParameter n;
  n.path = "n";
  n.unit = "1";
  n.distribution.kind = Distribution::normal;
  n.distribution.mean = 10;
  n.distribution.std = 2;
  const SweepDefinition s = morris_sweep(6, 4, {uniform("a", 2.0, 6.0), n});
  const SamplePlan plan = build_plan(s, 99);
  const MorrisDesign d{2, 4, 99};
  for (long long i = 0; i < plan.samples; ++i) {
    const std::vector<double> v = d.point(i), row = plan.row(i);
    const double u0 = (v[0] * 3 + 0.5) / 4, u1 = (v[1] * 3 + 0.5) / 4;
    EXPECT_NEAR(row[0], 2.0 + 4.0 * u0, 1e-14 * 6);
    EXPECT_EQ(row[1], quantile(n.distribution, u1));
    EXPECT_TRUE(std::isfinite(row[1]));
    EXPECT_TRUE(u0 == 0.125 || u0 == 0.375 || u0 == 0.625 || u0 == 0.875) << u0;
  }
}

// --samples N keeps the first N rows of the plan (as a grid), never more than r (P + 1).
TEST(MorrisDesign, SamplesLimitKeepsTheFirstRows) {
  const SweepDefinition s = unit_cube(5, 4, 3);
  EXPECT_EQ(plan_size(s, 0), 20);
  EXPECT_EQ(plan_size(s, 7), 7);
  EXPECT_EQ(plan_size(s, 100), 20);
  const SamplePlan whole = build_plan(s, 3), part = build_plan(s, 3, 7);
  ASSERT_EQ(part.samples, 7);
  for (long long i = 0; i < 7; ++i) EXPECT_EQ(part.row(i), whole.row(i));
  EXPECT_EQ(part.design_layout().plan_samples, 7);
  EXPECT_EQ(whole.design_layout().kind, io::DesignKind::morris);
  EXPECT_EQ(whole.design_layout().groups, 5);
  EXPECT_EQ(whole.design_layout().morris_levels, 4);
  EXPECT_EQ(whole.design_layout().bootstrap, 200);
}

// Rows of f evaluated on the plan's values, as a run would give them.
std::vector<io::SampleRow> evaluate_plan(const SamplePlan& plan, const std::function<double(const std::vector<double>&)>& f) {
  std::vector<io::SampleRow> rows;
  for (long long i = 0; i < plan.samples; ++i) {
    io::SampleRow r;
    r.index = i;
    r.status = "ok";
    r.parameters = plan.row(i);
    r.F_max_N = f(r.parameters);
    rows.push_back(r);
  }
  return rows;
}

// f = sum c_j x_j of uniform inputs: every effect of factor j is c_j (high_j - low_j) (p-1)/p, so
// mu = that, mu* = its magnitude, sigma = 0; the factor with c = 0 has mu* = 0 exactly.
TEST(MorrisSummary, LinearFunctionHasConstantEffects) {
  const std::vector<double> c = {3.0, -2.0, 0.0, 0.5};
  const SweepDefinition s =
      morris_sweep(12, 4, {uniform("a", 1.0, 2.0), uniform("b", -5.0, 5.0), uniform("c", 0.0, 7.0), uniform("d", 100.0, 140.0)});
  const SamplePlan plan = build_plan(s, 11);
  const auto rows = evaluate_plan(plan, [&](const std::vector<double>& x) {
    double f = 0;
    for (std::size_t j = 0; j < c.size(); ++j) f += c[j] * x[j];
    return f;
  });
  const io::SummaryData sum = io::summarize(rows, 4, {0.5}, plan.design_layout());
  ASSERT_TRUE(sum.morris);
  EXPECT_EQ(sum.morris->trajectories, 12);
  const io::MorrisQuantity& m = sum.morris->quantities[0];
  const std::vector<double> width = {1.0, 10.0, 7.0, 40.0};
  for (std::size_t j = 0; j < c.size(); ++j) {
    const double ee = c[j] * width[j] * 3.0 / 4.0;
    // a few roundings of f (|f| <= ~80) over Delta = 2/3
    const double tol = 1e-12 * 100;
    EXPECT_EQ(m.count[j], 12) << j;
    EXPECT_NEAR(m.mu[j], ee, tol) << j;
    EXPECT_NEAR(m.mu_star[j], std::abs(ee), tol) << j;
    EXPECT_NEAR(m.sigma[j], 0.0, tol) << j;
    EXPECT_NEAR(m.mu_star_ci[j][0], std::abs(ee), tol) << j;
    EXPECT_NEAR(m.mu_star_ci[j][1], std::abs(ee), tol) << j;
  }
  EXPECT_EQ(m.mu_star[2], 0.0);
  EXPECT_EQ(m.sigma[2], 0.0);
  // F_max_eigen_N and F_adm_passive_N were not evaluated.
  EXPECT_EQ(sum.morris->quantities[1].count, std::vector<int64_t>(4, 0));
  EXPECT_TRUE(std::isnan(sum.morris->quantities[2].mu_star[0]));
}

// f = x1 x2 on (0, 1)^2 (plus a third inert factor): the effect of x1 is x2 (p-1)/p with x2 as
// it is at x1's step, so mu*_1 and sigma_1 are the mean and std of those x2 (read from the rows,
// not from the design's steps); sigma > 0.
TEST(MorrisSummary, InteractionGivesSpreadEffects) {
  const int p = 4;
  const SweepDefinition s = unit_cube(30, p, 3);
  const SamplePlan plan = build_plan(s, 5);
  const auto rows = evaluate_plan(plan, [](const std::vector<double>& x) { return x[0] * x[1]; });
  const io::SummaryData sum = io::summarize(rows, 3, {0.5}, plan.design_layout());
  ASSERT_TRUE(sum.morris);
  std::vector<double> expected;  // (p-1)/p x2 at the step where x1 changes
  for (long long t = 0; t < 30; ++t)
    for (long long k = 0; k < 3; ++k) {
      const auto& a = rows[static_cast<std::size_t>(t * 4 + k)].parameters;
      const auto& b = rows[static_cast<std::size_t>(t * 4 + k + 1)].parameters;
      if (a[0] != b[0]) expected.push_back((p - 1.0) / p * a[1]);
    }
  ASSERT_EQ(expected.size(), 30u);
  double mean = 0;
  for (double e : expected) mean += e;
  mean /= 30;
  double ss = 0;
  for (double e : expected) ss += (e - mean) * (e - mean);
  const double sigma = std::sqrt(ss / 29);
  const io::MorrisQuantity& m = sum.morris->quantities[0];
  EXPECT_NEAR(m.mu[0], mean, 1e-14);
  EXPECT_NEAR(m.mu_star[0], mean, 1e-14);
  EXPECT_NEAR(m.sigma[0], sigma, 1e-14);
  EXPECT_GT(m.sigma[0], 0.1);  // x2 takes the levels 1/8 .. 7/8: effects 3/32 .. 21/32
  for (double e : expected) EXPECT_TRUE(e == 3.0 / 32 || e == 9.0 / 32 || e == 15.0 / 32 || e == 21.0 / 32) << e;
  EXPECT_EQ(m.mu_star[2], 0.0);
  EXPECT_GT(m.mu_star[1], 0.0);
  EXPECT_LE(m.mu_star_ci[0][0], m.mu_star[0] + 0.05);
  EXPECT_LT(m.mu_star_ci[0][0], m.mu_star_ci[0][1]);
}

// A failed sample drops the effects of its two steps (one at a trajectory's end), and counts say so.
TEST(MorrisSummary, FailedSampleDropsItsEffects) {
  const SweepDefinition s = unit_cube(4, 4, 3);
  const SamplePlan plan = build_plan(s, 21);
  auto rows = evaluate_plan(plan, [](const std::vector<double>& x) { return x[0] + 2 * x[1] + 3 * x[2]; });
  rows[5].status = "error";  // trajectory 1, point 1: its steps 0 and 1
  rows[5].F_max_N = io::kNotEvaluated;
  rows[11].F_max_N = NAN;    // trajectory 2, point 3 (the last): its step 2; status ok, not finite
  const io::DesignLayout d = plan.design_layout();
  const io::SummaryData sum = io::summarize(rows, 3, {0.5}, d);
  std::vector<int64_t> expected(3, 4);
  const auto s1 = d.morris_steps(1), s2 = d.morris_steps(2);
  --expected[s1[0].factor];
  --expected[s1[1].factor];
  --expected[s2[2].factor];
  EXPECT_EQ(sum.morris->quantities[0].count, expected);
  EXPECT_EQ(sum.n_error, 1);
}

}  // namespace
}  // namespace buckle::study
