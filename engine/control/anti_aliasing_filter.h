#pragma once
// The analog anti-aliasing low-pass in front of each gauge's ADC (controller.sensor,
// controller_parameters.h): a Butterworth filter of order n and cutoff f_aa,
//
//   |H(j omega)|^2 = 1 / (1 + (omega / omega_aa)^(2n)),   H(0) = 1,   omega_aa = 2 pi f_aa,
//
// poles omega_aa exp(j pi (2k + n - 1) / (2n)), k = 1..n, realised as a cascade of sections
// with unit DC gain (the lowest damping first): per complex pole pair with damping
// zeta_k = sin(pi (2k - 1) / (2n)) the states (x, v) with
//   dx/dt = omega_aa v,   dv/dt = omega_aa (in - x) - 2 zeta_k omega_aa v,   out = x
// (v = (dx/dt) / omega_aa keeps both states in the input's units), and for odd n one real
// pole dx/dt = omega_aa (in - x). Continuous, SISO, no feedthrough (D = 0).
//
// It is hardware, part of the plant that the controller samples: the truth model carries it in
// both loops (simulate/planar_plant.h) and a model-based design can carry it in its design model.

#include <complex>

#include "engine/control/linear_controller.h"

namespace buckle::control {

// A [n x n], B [n x 1], C [1 x n], D [1 x 1] = 0; n = order >= 1, cutoff > 0 [Hz].
StateSpace butterworth_lowpass(int order, double cutoff_Hz);

// H(j 2 pi f) of a continuous SISO system (A, B, C, D).
std::complex<double> continuous_frequency_response(const StateSpace& s, double f_Hz);

}  // namespace buckle::control
