#include "engine/control/measurement.h"

#include <cmath>
#include <numbers>

namespace buckle::control {
namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;
}

FirstOrderSection highpass_differentiator_discrete(double f_c, double fs) {
  // H(z) = wc a (z - 1) / ((a + wc) z - (a - wc)) = d (z - 1) / (z - p) = d + d (p - 1) / (z - p)
  const double T = 1.0 / fs, wc = two_pi * f_c;
  const double a = wc / std::tan(wc * T / 2.0);
  const double p = (a - wc) / (a + wc);
  const double d = wc * a / (a + wc);
  return {p, 1.0, d * (p - 1.0), d};
}

FirstOrderSection integrator_discrete(double fs) {
  // H(z) = (T/2) (z + 1) / (z - 1) = T/2 + T / (z - 1)
  const double T = 1.0 / fs;
  return {1.0, 1.0, T, T / 2.0};
}

FirstOrderSection lowpass_discrete(double f_u, double fs) {
  // H(z) = wu (z + 1) / ((a + wu) z - (a - wu)) = g (z + 1) / (z - p) = g + g (1 + p) / (z - p)
  const double T = 1.0 / fs, wu = two_pi * f_u;
  const double a = wu / std::tan(wu * T / 2.0);
  const double p = (a - wu) / (a + wu);
  const double g = wu / (a + wu);
  return {p, 1.0, g * (1.0 + p), g};
}

FirstOrderSection highpass_differentiator_continuous(double f_c) {
  const double wc = two_pi * f_c;  // x' = -wc x + wc in, out = wc (in - x)
  return {-wc, wc, -wc, wc};
}

FirstOrderSection integrator_continuous() { return {0.0, 1.0, 1.0, 0.0}; }

FirstOrderSection lowpass_continuous(double f_u) {
  const double wu = two_pi * f_u;
  return {-wu, wu, 1.0, 0.0};
}

std::complex<double> discrete_response(const FirstOrderSection& s, double f, double fs) {
  const std::complex<double> z = std::exp(std::complex<double>(0.0, two_pi * f / fs));
  return s.d + s.c * s.b / (z - s.a);
}

std::complex<double> continuous_response(const FirstOrderSection& s, double f) {
  const std::complex<double> jw(0.0, two_pi * f);
  return s.d + s.c * s.b / (jw - s.a);
}

}  // namespace buckle::control
