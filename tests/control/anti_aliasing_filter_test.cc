// Tests of engine/control/anti_aliasing_filter: the Butterworth low-pass as a cascade of
// sections. Oracles: the Butterworth magnitude 1 / sqrt(1 + (f / f_aa)^(2n)) at every
// frequency (which no other filter of order n has), its poles on the circle of radius
// omega_aa at the Butterworth angles, unit DC gain.

#include "engine/control/anti_aliasing_filter.h"

#include <gtest/gtest.h>

#include <complex>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace buckle::control {
namespace {

TEST(AntiAliasingFilter, MagnitudeIsButterworthAtEveryFrequency) {
  for (int n = 1; n <= 8; ++n) {
    const double fc = 2500.0;
    const StateSpace s = butterworth_lowpass(n, fc);
    ASSERT_EQ(s.states(), n);
    for (double f : {0.0, 10.0, 500.0, 2500.0, 4000.0, 17300.0}) {
      const double expected = 1.0 / std::sqrt(1.0 + std::pow(f / fc, 2.0 * n));
      EXPECT_NEAR(std::abs(continuous_frequency_response(s, f)), expected, 1e-12) << "n " << n << " f " << f;
    }
    EXPECT_NEAR(continuous_frequency_response(s, 0.0).real(), 1.0, 1e-14);
  }
}

TEST(AntiAliasingFilter, PolesAreTheButterworthPoles) {
  for (int n : {2, 5}) {
    const double w = 2 * std::numbers::pi * 1000.0;
    const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(butterworth_lowpass(n, 1000.0).A).eigenvalues();
    for (int k = 1; k <= n; ++k) {
      const std::complex<double> expected = std::polar(w, std::numbers::pi * (2 * k + n - 1) / (2.0 * n));
      EXPECT_NEAR((poles.array() - expected).abs().minCoeff(), 0.0, 1e-9 * w) << "n " << n << " k " << k;
    }
  }
}

TEST(AntiAliasingFilter, RefusesAnOrderOrCutoffThatIsNoFilter) {
  EXPECT_THROW(butterworth_lowpass(0, 1000.0), std::invalid_argument);
  EXPECT_THROW(butterworth_lowpass(2, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::control
