#pragma once
// Measurement chain of Fig. 3: strain gauges y = C_0 r (eq. 6), modal filter q_m = (C_0 Phi)^-1 y
// (eq. 26, in gain_schedule.h), a first-order Butterworth high-pass used as differentiator for
// dq_m/dt, an integrator for x_i (eq. 16), and an optional first-order low-pass on the
// commanded forces (cutoff f_u, a software design choice distinct from actuator bandwidth).
//
// Continuous forms (for analysis), omega = 2 pi f:
//   differentiator  H(s) = omega_c s / (s + omega_c)   (high-pass scaled to unit slope: dq/dt
//                   for f << f_c, gain omega_c above)
//   integrator      H(s) = 1 / s
//   low-pass        H(s) = omega_u / (s + omega_u)
// Discrete forms at sample period T: the bilinear (Tustin) transform s = a (z - 1) / (z + 1),
// with a = omega_c / tan(omega_c T / 2) (prewarped, so the cutoff is exact) for the two filters
// and a = 2 / T for the integrator (trapezoidal rule). Tustin is chosen because it maps the
// stable half-plane onto the unit disc (a stable analogue filter stays stable at any sample
// rate), keeps the Butterworth magnitude shape without aliasing, and has direct feedthrough:
// the command at sample k uses the measurement of sample k (no extra delay, as in the paper's
// continuous block diagram).
//
// Each filter is a first-order section, per channel:
//   x[k+1] = a x[k] + b in[k],   out[k] = c x[k] + d in[k]      (discrete)
//   dx/dt  = a x + b in,          out   = c x + d in             (continuous)

#include <complex>

namespace buckle::control {

struct FirstOrderSection {
  double a = 0, b = 0, c = 0, d = 0;
  // State for which a constant input `in` gives a constant state (steady state), if a != 1.
  double steady_state(double in) const { return b * in / (1.0 - a); }
};

FirstOrderSection highpass_differentiator_discrete(double cutoff_Hz, double sample_rate_Hz);
FirstOrderSection integrator_discrete(double sample_rate_Hz);
FirstOrderSection lowpass_discrete(double cutoff_Hz, double sample_rate_Hz);

FirstOrderSection highpass_differentiator_continuous(double cutoff_Hz);
FirstOrderSection integrator_continuous();
FirstOrderSection lowpass_continuous(double cutoff_Hz);

// Frequency responses H(e^{j omega T}) and H(j omega) of a section at frequency f [Hz].
std::complex<double> discrete_response(const FirstOrderSection& s, double f_Hz, double sample_rate_Hz);
std::complex<double> continuous_response(const FirstOrderSection& s, double f_Hz);

}  // namespace buckle::control
