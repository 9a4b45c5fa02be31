// Tests of engine/study/distributions: Phi and Phi^-1 against high-precision values, the inverse
// CDFs of the four distributions, and their means and standard deviations.
//
// Reference values were computed once with mpmath 1.3 at 50-80 significant digits (Phi = ncdf;
// Phi^-1 by findroot on log ncdf(x) - log p in the lower half and ncdf(-x) - (1 - p) in the
// upper half, for the EXACT double value of each p; truncated-normal moments by quad of x phi and
// (x - m)^2 phi over the interval) and are printed to 20 digits, i.e. exact to double precision.

#include "engine/study/distributions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace buckle::study {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2^-52

double phi(double z) { return std::exp(-z * z / 2) / std::sqrt(2 * std::numbers::pi); }

struct QuantileCase {
  double p, x;
};

// Phi^-1 of the exact double p. The set covers the central rational branch (|p - 1/2| <=
// 0.47575), both tails, the branch points 0.02425 / 0.97575, the smallest and largest values
// open_uniform() can return (2^-53, 1 - 2^-53), p within 2^-20 of the median (x tiny: relative
// accuracy there needs the residual without cancellation against 1/2) and deep tails down to
// 1e-300.
const QuantileCase kQuantiles[] = {
    {0.975, 1.9599639845400538556},       {0.025, -1.9599639845400542118},
    {1e-10, -6.3613409024040561991},      {0.9, 1.2815515655446005935},
    {0.995, 2.5758293035489004539},       {0.02425, -1.9729610513118848376},
    {0.97575, 1.9729610513118849594},     {0.3, -0.52440051270804081597},
    {1e-05, -4.2648907939228246102},      {0.75, 0.6744897501960817432},
    {1e-300, -37.047096299361199237},     {1e-100, -21.273453560965324294},
    {1e-15, -7.9413453261709967713},      {0.5000009536743164, 2.3905070062955740613e-6},
    {0.999999, 4.7534243088170877657},    {0.9999999999999999, 8.2095361516013868556},
    {1.1102230246251565e-16, -8.2095361516013868556},
    {0.6, 0.25334710313579974132},        {0.02, -2.0537489106318230443},
    {0.98, 2.0537489106318226861},
};

// 1e-14 relative: the references are exact to double precision; Acklam + one Halley step with
// an accurate residual lands within a few ulp (2.2e-16) of them (measured: <= 2.3e-16 over this
// set), so 1e-14 leaves a margin of ~45 ulp for libm differences in exp / erf / erfc / log and
// still catches an unrefined Acklam value (error up to 1.2e-9) or a cancelling residual (why
// the upper tail is evaluated symmetrically: directly it is only good to 1e-9).
TEST(NormalQuantile, MatchesHighPrecisionValues) {
  for (const QuantileCase& c : kQuantiles) {
    const double x = normal_quantile(c.p);
    EXPECT_NEAR(x, c.x, 1e-14 * std::abs(c.x)) << "p = " << c.p;
  }
  EXPECT_EQ(normal_quantile(0.5), 0.0);
  // The value the brief quotes, as a decimal: Phi^-1(0.975) = 1.959963984540054.
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-14 * 1.96);
}

// For dyadic p, 1 - p is exact, so the two halves must mirror each other exactly.
TEST(NormalQuantile, IsAntisymmetricAboutTheMedian) {
  for (int k = 1; k < 1024; ++k) {
    const double p = k / 1024.0;
    ASSERT_EQ(normal_quantile(1 - p), -normal_quantile(p)) << "p = " << p;
  }
  ASSERT_EQ(normal_quantile(1 - 0x1.0p-53), -normal_quantile(0x1.0p-53));
}

// Phi = erfc(-z / sqrt 2) / 2: erfc is good to a few ulp, but the rounding of z / sqrt 2 (half
// an ulp) is amplified by Phi's condition number kappa = |z| phi(z) / Phi(z) (~z^2 in the far
// lower tail: 1400 at z = -37.5, where the measured error is 1.4e-13). Tolerance relative
// 1e-14 + 4 eps kappa. Phi(8) = 1 - 6.2e-16 is only resolved to its absolute 1e-16.
TEST(NormalCdf, MatchesHighPrecisionValues) {
  const struct {
    double z, Phi;
  } cases[] = {{1.96, 0.97500210485177956379}, {-1.96, 0.024997895148220436213}, {0.0, 0.5},
               {-8.0, 6.2209605742717841235e-16}, {0.5, 0.69146246127401310364},
               {-3.0, 0.0013498980316300945267}, {-37.5, 4.6053530095819548438e-308}};
  for (const auto& c : cases) {
    const double kappa = std::abs(c.z) * phi(c.z) / c.Phi;
    EXPECT_NEAR(normal_cdf(c.z), c.Phi, (1e-14 + 4 * kEps * kappa) * c.Phi) << "z = " << c.z;
  }
  EXPECT_NEAR(normal_cdf(8.0), 0.9999999999999993779, kEps);
}

// Phi(Phi^-1(p)) = p up to the conditioning of Phi at x = Phi^-1(p): a relative error r of x
// becomes kappa r in Phi with kappa = |x| phi(x) / Phi(x) (about x^2 in the far lower tail), and
// Phi itself adds a few ulp. Tolerance 8 eps (1 + kappa) relative to min(p, 1 - p): 8 ulp for
// the few-ulp errors of both functions, kappa for the propagation (measured worst case over this
// grid: 3.7e-15 at p = 6e-6, 2.7e-13 at p = 1e-245, each about a tenth of its tolerance).
TEST(NormalQuantile, RoundTripThroughTheCdf) {
  auto check = [](double p) {
    const double x = normal_quantile(p);
    const double tail = std::min(p, 1 - p);
    const double kappa = std::abs(x) * phi(x) / tail;
    const double back = normal_cdf(x);
    EXPECT_NEAR(back, p, 8 * kEps * (1 + kappa) * tail) << "p = " << p << ", x = " << x;
  };
  for (int i = 1; i < 20000; ++i) check(i / 20000.0);
  for (int k = -300; k <= -1; ++k) check(std::pow(10.0, k));
  for (int k = 1; k <= 53; ++k) check(1 - std::ldexp(1.0, -k));
}

// ---- inverse CDFs -----------------------------------------------------------------------------

TEST(Quantile, UniformNormalLognormalAreTheirClosedForms) {
  DistributionSpec u;
  u.kind = Distribution::uniform;
  u.low = 182.78;
  u.high = 202.02;
  EXPECT_EQ(quantile(u, 0.0), 182.78);
  EXPECT_DOUBLE_EQ(quantile(u, 0.25), 182.78 + 0.25 * (202.02 - 182.78));  // 4 ulp: the same expression, up to contraction

  DistributionSpec n;
  n.kind = Distribution::normal;
  n.mean = 22e6;
  n.std = 0.66e6;
  // mean + std Phi^-1(u) with the tabulated quantile: 1e-14 relative as above.
  EXPECT_NEAR(quantile(n, 0.975), 22e6 + 0.66e6 * 1.9599639845400538556, 1e-14 * 23.3e6);
  EXPECT_EQ(quantile(n, 0.5), 22e6);

  DistributionSpec l;
  l.kind = Distribution::lognormal;
  l.median = 2.0;
  l.sigma_ln = 0.5;
  EXPECT_EQ(quantile(l, 0.5), 2.0);
  EXPECT_NEAR(quantile(l, 0.025), 2.0 * std::exp(0.5 * -1.9599639845400542118), 1e-14 * 0.75);
}

// The truncated normal's inverse CDF, checked through its defining residual:
// Phi((x - mean)/std) - Phi(alpha) = u (Phi(beta) - Phi(alpha)), all in the tail where Phi is
// accurate (for an interval above the mean with Phi(-.) mirrored). Tolerance: 1e-12 relative
// to the interval's mass (x carries a few ulp of relative error and Phi' / mass <= ~|z| amplifies
// it by at most ~30 for these intervals: 1e-12 is a margin of 20 over 30 * 8 eps).
TEST(Quantile, TruncatedNormalSatisfiesItsCdfEquation) {
  const struct {
    double mean, std, low, high;
  } cases[] = {{10, 2, 7, 15}, {10, 2, -INFINITY, 9}, {10, 2, 12, INFINITY}, {10, 2, 24, INFINITY},
               {75.8e9, 0.758e9, 73e9, 78.6e9}, {0, 1, 3, 3.5}, {0, 1, -3.5, -3}};
  for (const auto& c : cases) {
    DistributionSpec d;
    d.kind = Distribution::truncated_normal;
    d.mean = c.mean;
    d.std = c.std;
    d.low = c.low;
    d.high = c.high;
    const double a = (c.low - c.mean) / c.std, b = (c.high - c.mean) / c.std;
    const bool upper = a >= 0;
    const double mass = truncation_mass(a, b);
    for (double u : {0.001, 0.1, 0.37, 0.5, 0.9, 0.999}) {
      const double x = quantile(d, u);
      const double z = (x - c.mean) / c.std;
      const double lhs = upper ? normal_cdf(-a) - normal_cdf(-z) : normal_cdf(z) - normal_cdf(a);
      EXPECT_NEAR(lhs, u * mass, 1e-12 * mass) << "interval " << c.low << " .. " << c.high << ", u = " << u;
    }
  }
}

// An interval far above the mean (Phi(alpha) close to 1): evaluated naively, the quantile gives
// NaN for u near 1 and values below `low` for u near 0 (Phi(alpha) + u (Phi(beta) - Phi(alpha))
// rounds to 1, resp. Phi^-1(Phi(alpha)) < alpha): with low = mean + 7 std, 9 NaN and 16 values
// below `low` in 2e5 draws. Every u of the uniform grid, including the extremes open_uniform() can
// return, must give a finite value inside [low, high].
TEST(Quantile, TruncatedNormalStaysInsideItsBoundsForEveryUniform) {
  for (double alpha : {-3.0, 0.0, 3.0, 5.0, 7.0}) {
    for (double width : {0.5, static_cast<double>(INFINITY)}) {
      DistributionSpec d;
      d.kind = Distribution::truncated_normal;
      d.mean = 10;
      d.std = 2;
      d.low = 10 + 2 * alpha;
      d.high = d.low + 2 * width;
      double previous = -INFINITY;
      for (double u : {0x1.0p-53, 1e-12, 1e-6, 0.01, 0.5, 0.99, 1 - 1e-6, 1 - 1e-12, 1 - 0x1.0p-53}) {
        const double x = quantile(d, u);
        ASSERT_TRUE(std::isfinite(x)) << "alpha " << alpha << ", u = " << u;
        ASSERT_GE(x, d.low) << "alpha " << alpha << ", u = " << u;
        ASSERT_LE(x, d.high) << "alpha " << alpha << ", u = " << u;
        ASSERT_GE(x, previous) << "not increasing in u: alpha " << alpha << ", u = " << u;
        previous = x;
      }
      // u -> 0 is the lower bound itself to a few ulp of the scale (8 eps relative).
      EXPECT_NEAR(quantile(d, 0x1.0p-53), d.low, 8 * kEps * std::abs(d.low) + 1e-9 * d.std) << alpha;
    }
  }
}

// ---- means and standard deviations -----------------------------------------------------------

TEST(DistributionMoments, UniformNormalLognormalClosedForms) {
  DistributionSpec u;
  u.kind = Distribution::uniform;
  u.low = 1;
  u.high = 4;
  EXPECT_DOUBLE_EQ(distribution_mean(u), 2.5);
  EXPECT_DOUBLE_EQ(distribution_std(u), 3 / std::sqrt(12.0));
  DistributionSpec n;
  n.kind = Distribution::normal;
  n.mean = -3;
  n.std = 0.25;
  EXPECT_EQ(distribution_mean(n), -3);
  EXPECT_EQ(distribution_std(n), 0.25);
  // Lognormal from mean m = 2 and relative std r = 0.5 (the parser's parameterisation):
  // median = m / sqrt(1 + r^2), sigma_ln = sqrt(ln(1 + r^2)) must give back mean 2 and std 1
  // (closed forms; a few ulp of rounding in sqrt / log / exp: 1e-14 relative).
  DistributionSpec l;
  l.kind = Distribution::lognormal;
  l.median = 2 / std::sqrt(1.25);
  l.sigma_ln = std::sqrt(std::log(1.25));
  EXPECT_NEAR(distribution_mean(l), 2.0, 1e-14 * 2);
  EXPECT_NEAR(distribution_std(l), 1.0, 1e-14);
}

// Truncated-normal moments against numerical quadrature (mpmath). The mean m = (phi(a) -
// phi(b)) / Z has a few ulp of error per term: 1e-13 relative. The variance
// v = 1 + (a phi(a) - b phi(b)) / Z - m^2 (standardised) cancels: its terms are up to
// C = (1 + |a phi(a) - b phi(b)| / Z + m^2) / v times larger than v (C = 2800 for the one-sided
// interval 7 std above the mean, where v = 0.018 comes from terms of ~51), so its rounding
// error is ~C eps; tolerance on the std (half the variance's relative error) 8 eps C + 1e-14
// (measured there: 6.6e-13 relative, C eps = 6.2e-13). C is computed from the reference
// values, not from the code under test. Before the cancellation-free mass (truncation_mass) the
// 7-std interval's mean was off by 2.4e-5 relative.
TEST(DistributionMoments, TruncatedNormalMatchesQuadrature) {
  const struct {
    double mean, std, low, high, m, s;
  } cases[] = {
      {10, 2, 7, 15, 10.241620998563197688, 1.7071065298604752653},
      {10, 2, -INFINITY, 9, 7.7178444592638710382, 1.0363019003280442623},
      {10, 2, 12, INFINITY, 13.050270552321962418, 0.89240722894953913871},
      {10, 2, 24, INFINITY, 24.275091226453006553, 0.2702732816733628331},
      {0, 1, -1, 1, 0.0, 0.53956009375489697273},
  };
  for (const auto& c : cases) {
    DistributionSpec d;
    d.kind = Distribution::truncated_normal;
    d.mean = c.mean;
    d.std = c.std;
    d.low = c.low;
    d.high = c.high;
    EXPECT_NEAR(distribution_mean(d), c.m, 1e-13 * std::max(std::abs(c.m), c.std)) << c.low << " .. " << c.high;
    const double a = (c.low - c.mean) / c.std, b = (c.high - c.mean) / c.std;
    const double Z = normal_cdf(b) - normal_cdf(a);  // ~1e-4 relative for the far tail: enough for C
    const auto z_phi = [](double z) { return std::isfinite(z) ? z * phi(z) : 0.0; };
    const double m = (c.m - c.mean) / c.std, v = (c.s / c.std) * (c.s / c.std);
    const double C = (1 + std::abs(z_phi(a) - z_phi(b)) / Z + m * m) / v;
    EXPECT_NEAR(distribution_std(d), c.s, (1e-14 + 8 * kEps * C) * c.s) << c.low << " .. " << c.high << ", C = " << C;
  }
}

}  // namespace
}  // namespace buckle::study
