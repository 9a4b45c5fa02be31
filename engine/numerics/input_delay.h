#pragma once
// A computation delay of d = m + f sample periods (m = floor(d), 0 <= f < 1) in front of a
// zero-order hold, exact (the modified z-transform; Franklin, Powell & Workman, Digital Control
// of Dynamic Systems, 3rd ed., §4.3.4): the command u_k computed from the measurement at kT is
// held from kT + dT on, so over the period [kT, (k+1)T) the hold outputs u_(k-m-1) until
// kT + fT and u_(k-m) after it:
//
//   x_(k+1) = E x_k + G_late u_(k-m) + (G - G_late) u_(k-m-1),
//   G = Gamma(T), G_late = Gamma((1 - f) T),  Gamma(t) = int_0^t expm(A s) ds B_u
//
// (the part of the period after the switch is the last (1 - f) T of it, whose input response
// is that of a hold over (1 - f) T; the part before contributes the rest of Gamma(T)). With
// f = 0, G_late = G and the second term vanishes.
//
// As one discrete system the delayed commands become states: z = [x; p_1; ...; p_b] with
// p_j = u_(k-j) and b = m + (f > 0 ? 1 : 0) buffers of the delayed inputs,
//   p_1+ = u_k,  p_j+ = p_(j-1),
//   x+ = E x + G_late (m = 0 ? u_k : p_m) + (G - G_late) p_(m+1)   (the last term if f > 0)
// Only the first `delayed` input columns are delayed (the commands); the others (here the
// imperfection force, constant) act undelayed through G. d = 0 returns (E, G) unchanged.
//
// Units: d in samples, T in s; the buffers carry the inputs' units.

#include <Eigen/Dense>

namespace buckle::numerics {

struct DelayedHold {
  Eigen::MatrixXd E;  // [n + b q, n + b q]   (q = delayed inputs)
  Eigen::MatrixXd G;  // [n + b q, inputs]
};

// b: the number of delayed past commands the augmented state holds.
int delay_buffers(double delay_samples);

// The fraction f of d = m + f (0 for an integer delay).
double delay_fraction(double delay_samples);

// The augmented system above from E [n x n], G = Gamma(T) [n x inputs] and, when the delay
// has a fraction, G_late = Gamma((1 - f) T) [n x inputs] (ignored, may be empty, otherwise).
// Throws std::invalid_argument for a negative or non-finite delay, or sizes that do not fit.
DelayedHold delay_inputs(const Eigen::MatrixXd& E, const Eigen::MatrixXd& G, const Eigen::MatrixXd& G_late,
                         int delayed, double delay_samples);

// The delayed system's output matrix for the undelayed one's C [p x n]: [C 0].
Eigen::MatrixXd delayed_outputs(const Eigen::MatrixXd& C, int delayed, double delay_samples);

}  // namespace buckle::numerics
