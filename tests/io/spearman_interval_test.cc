// spearman_interval(): the Fisher-z interval of a Spearman coefficient against numbers computed
// once by SciPy/numpy (the script line with each), the noise level, and the edge cases (n < 4,
// NaN, rho = +-1, |rho| a rounding above 1).

#include "engine/io/spearman_interval.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/io/summary.h"

namespace buckle::io {
namespace {

constexpr double kTol = 1e-14;

// A fixed data set with ties in x and in y (n = 12).
const std::vector<double> kX{3.1, 1.2, 4.4, 1.2, 5.0, 9.3, 2.6, 5.0, 3.8, 7.7, 6.1, 0.4};
const std::vector<double> kY{2.0, 0.5, 3.3, 1.9, 1.9, 8.8, 0.7, 4.1, 4.6, 6.0, 3.9, 1.1};

// /usr/bin/python3 -c 'import numpy as np, scipy.stats as st
//   x=[3.1,1.2,4.4,1.2,5.0,9.3,2.6,5.0,3.8,7.7,6.1,0.4]; y=[2.0,0.5,3.3,1.9,1.9,8.8,0.7,4.1,4.6,6.0,3.9,1.1]
//   r=st.spearmanr(x,y).statistic; n=len(x); h=1.959964*np.sqrt(1.06/(n-3))
//   print(repr(r), repr(np.tanh(np.arctanh(r)-h)), repr(np.tanh(np.arctanh(r)+h)), repr(np.tanh(h)))'
// -> 0.8189819326332775 0.44710990450420945 0.9494680673459491 0.5867108258974815
TEST(SpearmanInterval, AgreesWithScipyOnAFixedDataSet) {
  const double rho = spearman(kX, kY);
  EXPECT_NEAR(rho, 0.8189819326332775, kTol);
  const SpearmanInterval ci = spearman_interval(rho, 12);
  EXPECT_NEAR(ci.low, 0.44710990450420945, kTol);
  EXPECT_NEAR(ci.high, 0.9494680673459491, kTol);
  EXPECT_NEAR(spearman_noise_level(12), 0.5867108258974815, kTol);
  // The interval is symmetric in z: the negated data give the negated interval.
  std::vector<double> minus_y;
  for (double y : kY) minus_y.push_back(-y);
  const SpearmanInterval neg = spearman_interval(spearman(kX, minus_y), 12);
  EXPECT_NEAR(neg.low, -0.9494680673459491, kTol);
  EXPECT_NEAR(neg.high, -0.44710990450420945, kTol);
}

// /usr/bin/python3 -c 'import numpy as np
//   for n in (4,5,50,1000): print(n, repr(np.tanh(1.959964*np.sqrt(1.06/(n-3)))))'
// -> 4 0.9652710863808908, 5 0.8910244712985018, 50 0.28612618838388254, 1000 0.06382087620150469
TEST(SpearmanInterval, NoiseLevelIsWhereTheIntervalReachesZero) {
  EXPECT_NEAR(spearman_noise_level(4), 0.9652710863808908, kTol);
  EXPECT_NEAR(spearman_noise_level(5), 0.8910244712985018, kTol);
  EXPECT_NEAR(spearman_noise_level(50), 0.28612618838388254, kTol);
  EXPECT_NEAR(spearman_noise_level(1000), 0.06382087620150469, kTol);
  EXPECT_NEAR(spearman_z_standard_error(50), std::sqrt(1.06 / 47), kTol);
  // At the noise level the interval's inner end is 0; just above it excludes 0, just below not.
  const double c = spearman_noise_level(50);
  EXPECT_NEAR(spearman_interval(c, 50).low, 0.0, kTol);
  EXPECT_NEAR(spearman_interval(-c, 50).high, 0.0, kTol);
  EXPECT_GT(spearman_interval(c + 1e-9, 50).low, 0.0);
  EXPECT_LT(spearman_interval(c - 1e-9, 50).low, 0.0);
}

TEST(SpearmanInterval, EdgeCases) {
  for (int64_t n : {-1, 0, 1, 2, 3}) {
    const SpearmanInterval ci = spearman_interval(0.5, n);
    EXPECT_TRUE(std::isnan(ci.low) && std::isnan(ci.high)) << n;
    EXPECT_TRUE(std::isnan(spearman_noise_level(n))) << n;
    EXPECT_TRUE(std::isnan(spearman_z_standard_error(n))) << n;
  }
  const SpearmanInterval nan = spearman_interval(std::nan(""), 50);
  EXPECT_TRUE(std::isnan(nan.low) && std::isnan(nan.high));
  // rho = +-1 (and a rounding beyond): [rho, rho].
  for (double rho : {1.0, -1.0, std::nextafter(1.0, 2.0)}) {
    const SpearmanInterval ci = spearman_interval(rho, 10);
    EXPECT_EQ(ci.low, rho);
    EXPECT_EQ(ci.high, rho);
  }
  // rho = 0: symmetric about 0 with half-width the noise level.
  const SpearmanInterval zero = spearman_interval(0.0, 50);
  EXPECT_NEAR(zero.high, spearman_noise_level(50), kTol);
  EXPECT_NEAR(zero.low, -spearman_noise_level(50), kTol);
  // n = 4, the smallest n with an interval: finite and inside (-1, 1).
  const SpearmanInterval four = spearman_interval(0.8, 4);
  EXPECT_GT(four.low, -1.0);
  EXPECT_LT(four.high, 1.0);
  EXPECT_LT(four.low, 0.8);
  EXPECT_GT(four.high, 0.8);
}

}  // namespace
}  // namespace buckle::io
