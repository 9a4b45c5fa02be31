// Tests of engine/io/sobol_indices: the estimators against OpenTURNS 1.20 on fixed outputs, a
// closed form (an additive function), the bootstrap's determinism and percentile intervals,
// and refused input.

#include "engine/io/sobol_indices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace buckle::io {
namespace {

// f of group k, role r (0 A, 1 B, 2 + j AB^(j)); the same formula as the OpenTURNS script below.
double f(int k, int r) { return std::sin(1.3 * k + 0.7 * r) + 0.25 * k * r - 0.1 * r * r; }

TEST(SobolIndices, EqualOpenTurnsSaltelliAndJansen) {
  // Reference: OpenTURNS 1.20 (python3-openturns), outputs in its design order A, B, E_1..E_P
  // (f(k, r) at row r N + k), N = 8, P = 3:
  //   ot.SaltelliSensitivityAlgorithm(X, Y, N).getFirstOrderIndices()
  //   ot.JansenSensitivityAlgorithm(X, Y, N).getTotalOrderIndices()
  // (the estimators do not read the inputs X).
  const int N = 8, P = 3;
  std::vector<double> A, B;
  std::vector<std::vector<double>> AB(P);
  for (int k = 0; k < N; ++k) {
    A.push_back(f(k, 0));
    B.push_back(f(k, 1));
    for (int j = 0; j < P; ++j) AB[j].push_back(f(k, 2 + j));
  }
  const SobolEstimate e = sobol_indices(A, B, AB);
  const std::vector<double> first = {1.2282083684501026, 1.1203347386495863, 1.0934440885608336};
  const std::vector<double> total = {3.4955446736540243, 6.4069358809151495, 9.735792479324916};
  for (int j = 0; j < P; ++j) {
    EXPECT_NEAR(e.first_order[j], first[j], 1e-12 * std::abs(first[j])) << j;  // summation order only
    EXPECT_NEAR(e.total[j], total[j], 1e-12 * std::abs(total[j])) << j;
  }
}

TEST(SobolIndices, AdditiveFunctionClosedForm) {
  // f = x0 + 2 x1 on a full 2-level factorial of (A, B) pairs: f_AB^(0) = B0 + 2 A1, etc. With
  // A and B independent columns, the first-order estimator of an additive f is exact when
  // cross terms vanish; here checked against the formulas written out by hand.
  const std::vector<double> a0 = {0, 1, 0, 1, 0.5, 0.25}, a1 = {0, 0, 1, 1, 0.75, 0.1};
  const std::vector<double> b0 = {1, 0, 1, 0, 0.2, 0.9}, b1 = {1, 1, 0, 0, 0.3, 0.6};
  const std::size_t n = a0.size();
  std::vector<double> A(n), B(n);
  std::vector<std::vector<double>> AB(2, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    A[k] = a0[k] + 2 * a1[k];
    B[k] = b0[k] + 2 * b1[k];
    AB[0][k] = b0[k] + 2 * a1[k];
    AB[1][k] = a0[k] + 2 * b1[k];
  }
  double sum = 0, mA = 0, mB = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sum += A[k] + B[k] + AB[0][k] + AB[1][k];
    mA += A[k];
    mB += B[k];
  }
  const double mu = sum / (4.0 * n);
  mA /= n;
  mB /= n;
  double V = 0;
  for (double x : A) V += (x - mA) * (x - mA);
  V /= n - 1.0;
  const SobolEstimate e = sobol_indices(A, B, AB);
  for (int j = 0; j < 2; ++j) {
    double dot = 0, sq = 0;
    for (std::size_t k = 0; k < n; ++k) {
      dot += (AB[j][k] - mu) * (B[k] - mu);
      sq += (AB[j][k] - A[k]) * (AB[j][k] - A[k]);
    }
    EXPECT_NEAR(e.first_order[j], (dot / (n - 1.0) - (mA - mu) * (mB - mu)) / V, 1e-14);
    EXPECT_NEAR(e.total[j], sq / (2.0 * n - 1.0) / V, 1e-14);
  }
  // Jansen's total of column 1 (weight 2) exceeds column 0's.
  EXPECT_GT(e.total[1], e.total[0]);
}

TEST(SobolIndices, BootstrapIsDeterministicAndBracketsTheEstimate) {
  const int N = 256, P = 2;
  std::vector<double> A, B;
  std::vector<std::vector<double>> AB(P);
  for (int k = 0; k < N; ++k) {
    const double x0 = std::fmod(0.618034 * k, 1.0), x1 = std::fmod(0.414214 * k, 1.0);
    const double y0 = std::fmod(0.732051 * k + 0.3, 1.0), y1 = std::fmod(0.236068 * k + 0.6, 1.0);
    A.push_back(x0 + 3 * x1);
    B.push_back(y0 + 3 * y1);
    AB[0].push_back(y0 + 3 * x1);
    AB[1].push_back(x0 + 3 * y1);
  }
  const SobolIntervals a = sobol_indices_with_intervals(A, B, AB, 200, 9);
  const SobolIntervals b = sobol_indices_with_intervals(A, B, AB, 200, 9);
  const SobolIntervals c = sobol_indices_with_intervals(A, B, AB, 200, 10);
  const SobolIntervals none = sobol_indices_with_intervals(A, B, AB, 0, 9);
  for (int j = 0; j < P; ++j) {
    EXPECT_EQ(a.first_order_ci[j], b.first_order_ci[j]);
    EXPECT_EQ(a.total_ci[j], b.total_ci[j]);
    EXPECT_NE(a.first_order_ci[j], c.first_order_ci[j]);
    EXPECT_LT(a.first_order_ci[j][0], a.estimate.first_order[j]);
    EXPECT_GT(a.first_order_ci[j][1], a.estimate.first_order[j]);
    EXPECT_LT(a.total_ci[j][0], a.estimate.total[j]);
    EXPECT_GT(a.total_ci[j][1], a.estimate.total[j]);
    EXPECT_TRUE(std::isnan(none.first_order_ci[j][0]));
    EXPECT_TRUE(std::isnan(none.total_ci[j][1]));
    EXPECT_EQ(none.estimate.first_order[j], a.estimate.first_order[j]);
  }
}

TEST(SobolIndices, TooFewGroupsOrNoVarianceGiveNaNAndUnequalLengthsAreRefused) {
  const SobolEstimate one = sobol_indices({1}, {2}, {{3}});
  EXPECT_TRUE(std::isnan(one.first_order[0]));
  const SobolEstimate flat = sobol_indices({1, 1, 1}, {2, 3, 4}, {{3, 4, 5}});
  EXPECT_TRUE(std::isnan(flat.total[0]));
  EXPECT_THROW(sobol_indices({1, 2}, {2}, {{3, 4}}), std::invalid_argument);
  EXPECT_THROW(sobol_indices({1, 2}, {2, 3}, {{3}}), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::io
