#include "engine/control/gauge_readout.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace buckle::control {

GaugeReadout::GaugeReadout(const SensorParameters& sensor, uint64_t key)
    : sigma_(sensor.strain_noise_std), bits_(sensor.adc_bits), stream_(key) {
  if (bits_ > 0) {
    const double levels = std::ldexp(1.0, bits_);  // 2^b
    lsb_ = 2.0 * sensor.adc_range_strain / levels;
    lowest_ = -0.5 * levels * lsb_;
    highest_ = (0.5 * levels - 1.0) * lsb_;
  }
}

double GaugeReadout::quantize(double v) const {
  if (bits_ == 0) return v;
  return std::clamp(lsb_ * std::nearbyint(v / lsb_), lowest_, highest_);
}

double GaugeReadout::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(stream_.open_uniform()));
  const double phi = 2.0 * std::numbers::pi * stream_.uniform();
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

Eigen::Vector4d GaugeReadout::read(const Eigen::Vector4d& strain) {
  Eigen::Vector4d y = strain;
  if (sigma_ > 0)
    for (int i = 0; i < 4; ++i) y(i) += sigma_ * normal();
  if (bits_ > 0)
    for (int i = 0; i < 4; ++i) y(i) = quantize(y(i));
  return y;
}

}  // namespace buckle::control
