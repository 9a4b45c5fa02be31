#include "engine/io/spearman_interval.h"

#include <cmath>
#include <limits>

namespace buckle::io {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double spearman_z_standard_error(int64_t n) {
  if (n < 4) return kNaN;
  return std::sqrt(kSpearmanVarianceFactor / static_cast<double>(n - 3));
}

SpearmanInterval spearman_interval(double rho, int64_t n) {
  if (n < 4 || std::isnan(rho)) return {kNaN, kNaN};
  if (std::abs(rho) >= 1) return {rho, rho};
  const double z = std::atanh(rho), half_width = kNormalQuantile975 * spearman_z_standard_error(n);
  return {std::tanh(z - half_width), std::tanh(z + half_width)};
}

double spearman_noise_level(int64_t n) {
  if (n < 4) return kNaN;
  return std::tanh(kNormalQuantile975 * spearman_z_standard_error(n));
}

}  // namespace buckle::io
