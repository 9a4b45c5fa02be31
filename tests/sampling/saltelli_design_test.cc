// Tests of engine/sampling/saltelli_design (method "sobol"): the plan's group structure (AB^(j)
// rows equal A but for column j, from B), the scrambled points still a (0, m, 1)-net per
// coordinate and a (0, m, 2)-net in the first two dimensions (which the unscrambled Sobol
// points are), the scrambling itself (not Boost's raw points), determinism in the seed,
// --samples keeping the first plan rows, and the bootstrap stream of io/sobol_indices equal to
// RandomStream.

#include "engine/sampling/saltelli_design.h"

#include <gtest/gtest.h>

#include <boost/random/sobol.hpp>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "engine/io/sobol_indices.h"
#include "engine/io/summary.h"
#include "engine/numerics/random_stream.h"
#include "engine/sampling/sampling.h"
#include "engine/study/sweep_definition.h"

namespace buckle::study {
namespace {

SweepDefinition sobol_sweep(long long n, std::size_t parameters) {
  SweepDefinition s;
  s.method = SweepMethod::sobol;
  s.samples = n;
  for (std::size_t j = 0; j < parameters; ++j) {
    SweepParameter p;
    p.path = "x" + std::to_string(j);
    p.unit = "1";
    p.distribution.kind = Distribution::uniform;
    p.distribution.low = 10.0 * static_cast<double>(j);
    p.distribution.high = 10.0 * static_cast<double>(j) + 2.0;
    s.parameters.push_back(p);
  }
  return s;
}

TEST(SaltelliDesign, GroupsAreABAndABj) {
  const std::size_t P = 4;
  const SamplePlan plan = build_plan(sobol_sweep(16, P), 42);
  ASSERT_EQ(plan.samples, 16 * static_cast<long long>(P + 2));
  for (long long k = 0; k < 16; ++k) {
    const long long base = k * static_cast<long long>(P + 2);
    const std::vector<double> A = plan.row(base), B = plan.row(base + 1);
    for (std::size_t j = 0; j < P; ++j) EXPECT_NE(A[j], B[j]) << "group " << k << " column " << j;
    for (std::size_t j = 0; j < P; ++j) {
      const std::vector<double> AB = plan.row(base + 2 + static_cast<long long>(j));
      for (std::size_t c = 0; c < P; ++c) EXPECT_EQ(AB[c], c == j ? B[c] : A[c]) << "group " << k << " AB" << j << " col " << c;
      for (std::size_t c = 0; c < P; ++c) EXPECT_EQ(plan.value(base + 2 + static_cast<long long>(j), c), AB[c]);
    }
    // Values through the uniform's inverse CDF: inside [10 j, 10 j + 2].
    for (std::size_t j = 0; j < P; ++j) {
      EXPECT_GT(A[j], 10.0 * static_cast<double>(j));
      EXPECT_LT(A[j], 10.0 * static_cast<double>(j) + 2.0);
    }
  }
  const io::DesignLayout d = plan.design_layout();
  EXPECT_EQ(d.kind, io::DesignKind::saltelli);
  EXPECT_EQ(d.groups, 16);
  EXPECT_EQ(d.n_parameters, P);
  EXPECT_EQ(d.bootstrap, 1000);
  EXPECT_EQ(d.seed, 42u);
  EXPECT_EQ(plan.stored_values(), 0u);
}

TEST(SaltelliDesign, ScrambledPointsAreNetsPerCoordinateAndInTwoDimensions) {
  const std::size_t P = 3;
  const int m = 8;
  const long long N = 1LL << m;
  const SaltelliDesign design(P, 7);
  for (std::size_t d = 0; d < 2 * P; ++d) {
    std::set<long long> cells;
    for (long long k = 0; k < N; ++k) {
      const double u = design.point_unit(k, d);
      ASSERT_GT(u, 0.0);
      ASSERT_LT(u, 1.0);
      cells.insert(static_cast<long long>(std::floor(u * static_cast<double>(N))));
    }
    EXPECT_EQ(static_cast<long long>(cells.size()), N) << "dimension " << d << ": one point per 1/N interval";
  }
  auto top = [](uint64_t x, int bits) { return bits == 0 ? uint64_t{0} : x >> (64 - bits); };
  for (int a = 0; a <= m; ++a) {  // boxes 2^-a x 2^-(m - a): one point each
    std::set<std::pair<uint64_t, uint64_t>> boxes;
    for (long long k = 0; k < N; ++k) boxes.insert({top(design.scrambled(k, 0), a), top(design.scrambled(k, 1), m - a)});
    EXPECT_EQ(static_cast<long long>(boxes.size()), N) << "split " << a << " / " << m - a;
  }
}

TEST(SaltelliDesign, ScramblingChangesTheRawPoints) {
  const std::size_t P = 2;
  const SaltelliDesign design(P, 3);
  boost::random::sobol raw(2 * P);
  int differ = 0;
  for (long long k = 1; k < 64; ++k) {
    raw.seed(static_cast<boost::uint_least64_t>(k - 1));
    for (std::size_t d = 0; d < 2 * P; ++d) differ += static_cast<uint64_t>(raw()) != design.scrambled(k, d);
  }
  EXPECT_EQ(differ, 63 * 4);
  for (std::size_t d = 0; d < 2 * P; ++d) EXPECT_NE(design.scrambled(0, d), 0u) << "point 0 is shifted";
}

TEST(SaltelliDesign, SameSeedSamePlanOtherSeedOtherPlan) {
  const SweepDefinition s = sobol_sweep(8, 3);
  const SamplePlan a = build_plan(s, 1), b = build_plan(s, 1), c = build_plan(s, 2);
  int same = 0, differ = 0;
  for (long long i = 0; i < a.samples; ++i) {
    same += a.row(i) == b.row(i);
    differ += a.row(i) != c.row(i);
  }
  EXPECT_EQ(same, a.samples);
  EXPECT_EQ(differ, a.samples);
}

TEST(SaltelliDesign, SamplesLimitKeepsTheFirstPlanRows) {
  const SweepDefinition s = sobol_sweep(8, 2);
  const SamplePlan full = build_plan(s, 5), part = build_plan(s, 5, 10);
  EXPECT_EQ(plan_size(s, 10), 10);
  EXPECT_EQ(plan_size(s, 1000), 32);  // capped at N (P + 2), like a grid
  ASSERT_EQ(part.samples, 10);
  for (long long i = 0; i < part.samples; ++i) EXPECT_EQ(part.row(i), full.row(i));
  EXPECT_EQ(part.design_layout().groups, 2);  // complete groups only
}

// Ishigami's function f = sin x1 + a sin^2 x2 + b x3^4 sin x1 (a = 7, b = 0.1, x_i uniform on
// (-pi, pi)) through the plan and io::summarize, against its analytic indices (Ishigami &
// Homma 1990; Saltelli et al. 2008, sec. 4.9): with V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2,
// V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8, V3 = 0, V13 = 8 b^2 pi^8 / 225:
// S1 = V1/V, S2 = V2/V, S3 = 0, ST1 = (V1 + V13)/V, ST2 = V2/V, ST3 = V13/V.
TEST(SaltelliDesign, IshigamiIndicesLieInTheirBootstrapIntervals) {
  const double a = 7, b = 0.1, pi = std::acos(-1.0);
  SweepDefinition s = sobol_sweep(1 << 13, 3);
  for (SweepParameter& p : s.parameters) {
    p.distribution.low = -pi;
    p.distribution.high = pi;
  }
  const SamplePlan plan = build_plan(s, 2024);
  std::vector<io::SampleRow> rows(static_cast<std::size_t>(plan.samples));
  for (long long i = 0; i < plan.samples; ++i) {
    io::SampleRow& r = rows[static_cast<std::size_t>(i)];
    r.index = i;
    r.parameters = plan.row(i);
    const std::vector<double>& x = r.parameters;
    r.status = "ok";
    r.F_max_N = std::sin(x[0]) + a * std::sin(x[1]) * std::sin(x[1]) + b * std::pow(x[2], 4) * std::sin(x[0]);
  }
  io::DesignLayout d = plan.design_layout();
  d.quantities = {"F_max_N"};
  const io::SummaryData summary = io::summarize(rows, 3, {0.5}, d);
  ASSERT_TRUE(summary.sobol.has_value());
  const io::SobolQuantity& q = summary.sobol->quantities.at(0);
  EXPECT_EQ(q.groups_used, 1 << 13);
  const double pi4 = std::pow(pi, 4), pi8 = std::pow(pi, 8);
  const double V = a * a / 8 + b * pi4 / 5 + b * b * pi8 / 18 + 0.5;
  const double V1 = 0.5 * (1 + b * pi4 / 5) * (1 + b * pi4 / 5), V2 = a * a / 8, V13 = 8 * b * b * pi8 / 225;
  const std::vector<double> S = {V1 / V, V2 / V, 0.0}, ST = {(V1 + V13) / V, V2 / V, V13 / V};
  EXPECT_NEAR(S[0], 0.3139, 1e-4);  // the published values
  EXPECT_NEAR(S[1], 0.4424, 1e-4);
  EXPECT_NEAR(ST[2], 0.2437, 1e-4);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LE(q.first_order_ci[j][0], S[j]) << "S" << j + 1 << " = " << q.first_order[j];
    EXPECT_GE(q.first_order_ci[j][1], S[j]) << "S" << j + 1 << " = " << q.first_order[j];
    EXPECT_LE(q.total_ci[j][0], ST[j]) << "ST" << j + 1 << " = " << q.total[j];
    EXPECT_GE(q.total_ci[j][1], ST[j]) << "ST" << j + 1 << " = " << q.total[j];
    // Meaningful intervals: narrower than 0.1.
    EXPECT_LT(q.first_order_ci[j][1] - q.first_order_ci[j][0], 0.1) << j;
    EXPECT_LT(q.total_ci[j][1] - q.total_ci[j][0], 0.1) << j;
  }
}

}  // namespace
}  // namespace buckle::study
