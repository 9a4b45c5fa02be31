// Tests of engine/control/gauge_readout: the ADC model of the ramp (noise, quantisation).
// Oracles: the quantiser's closed form (levels k LSB, LSB = 2 R / 2^b, clamped to
// [-2^(b-1), 2^(b-1) - 1] LSB); the sample mean and variance of the noise against sigma with
// their sampling errors; reproducibility from the stream key.

#include "engine/control/gauge_readout.h"

#include <gtest/gtest.h>

#include <cmath>

namespace buckle::control {
namespace {

TEST(GaugeReadout, IdealReadsTheStrainUnchanged) {
  GaugeReadout r(SensorParameters{}, 1);
  EXPECT_TRUE(r.ideal());
  const Eigen::Vector4d y(1e-6, -2e-5, 3.3e-7, 0.0);
  EXPECT_EQ(r.read(y), y);
}

TEST(GaugeReadout, QuantisesToTheNearestLevelAndClampsAtFullScale) {
  SensorParameters s;
  s.adc_bits = 4;  // 16 levels over +-1e-3: LSB 1.25e-4, levels -8 .. 7 LSB
  s.adc_range_strain = 1e-3;
  GaugeReadout r(s, 1);
  const double lsb = 1.25e-4;
  EXPECT_DOUBLE_EQ(r.quantize(0.0), 0.0);
  EXPECT_DOUBLE_EQ(r.quantize(0.4 * lsb), 0.0);
  EXPECT_DOUBLE_EQ(r.quantize(0.6 * lsb), lsb);
  EXPECT_DOUBLE_EQ(r.quantize(-3.7 * lsb), -4 * lsb);
  EXPECT_DOUBLE_EQ(r.quantize(5e-3), 7 * lsb);
  EXPECT_DOUBLE_EQ(r.quantize(-5e-3), -8 * lsb);
  EXPECT_FALSE(r.ideal());
}

TEST(GaugeReadout, NoiseHasTheConfiguredStandardDeviation) {
  SensorParameters s;
  s.strain_noise_std = 3e-7;
  GaugeReadout r(s, 12345);
  const int n = 20000;  // 80000 draws
  double sum = 0, squares = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector4d e = r.read(Eigen::Vector4d::Zero());
    sum += e.sum();
    squares += e.squaredNorm();
  }
  const double draws = 4.0 * n;
  const double mean = sum / draws, var = squares / draws - mean * mean;
  // Standard errors: sigma / sqrt(N) for the mean, sigma^2 sqrt(2 / N) for the variance.
  EXPECT_LT(std::abs(mean), 4 * 3e-7 / std::sqrt(draws));
  EXPECT_LT(std::abs(var - 9e-14), 4 * 9e-14 * std::sqrt(2 / draws));
}

TEST(GaugeReadout, TheKeyDecidesTheNoise) {
  SensorParameters s;
  s.strain_noise_std = 1e-6;
  GaugeReadout a(s, 7), b(s, 7), c(s, 8);
  const Eigen::Vector4d y = Eigen::Vector4d::Constant(1e-5);
  const Eigen::Vector4d ya = a.read(y), yb = b.read(y), yc = c.read(y);
  EXPECT_EQ(ya, yb);
  EXPECT_NE(ya, yc);
}

}  // namespace
}  // namespace buckle::control
