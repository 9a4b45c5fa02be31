#pragma once
// The ADC of the measurement chain (controller.sensor, controller_parameters.h) as the ramp
// simulation applies it to the sampled gauge strains y = [eps_y1, eps_z1, eps_y2, eps_z2]
// (after the analog anti-aliasing filter, which is part of the plant):
//
//   y_read = Q(y + sigma n_k),   n_k ~ N(0, 1) independent per channel and sample
//   Q(v)   = clamp(LSB round(v / LSB), -2^(b-1) LSB, (2^(b-1) - 1) LSB),  LSB = 2 R / 2^b
//
// (a mid-tread quantiser of b bits over +-R = adc_range_strain; b = 0: Q is the identity).
// The noise is the gauge and amplifier noise as the ADC sees it, white at the sample rate with
// standard deviation sigma = strain_noise_std per sample. Normal draws: Box-Muller on the
// uniform doubles of one RandomStream (numerics/random_stream.h), both outputs of each pair
// used, so a sample's noise depends only on its stream key (the study seed and the sample index)
// and reproduces across threads, shards and resume.
//
// Noise and quantisation are nonlinear or random: the frozen-load analysis (simulate/stability.h)
// leaves them out and says so.

#include <Eigen/Dense>
#include <cstdint>

#include "engine/control/controller_parameters.h"
#include "engine/numerics/random_stream.h"

namespace buckle::control {

class GaugeReadout {
 public:
  GaugeReadout(const SensorParameters& sensor, uint64_t stream_key);

  bool ideal() const { return !(sigma_ > 0) && bits_ == 0; }
  // The ADC's reading of the strains of one sample (draws 4 normals if sigma > 0).
  Eigen::Vector4d read(const Eigen::Vector4d& strain);

  // Q(v) alone.
  double quantize(double v) const;

 private:
  double normal();

  double sigma_ = 0;
  int bits_ = 0;
  double lsb_ = 0, lowest_ = 0, highest_ = 0;
  study::RandomStream stream_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace buckle::control
