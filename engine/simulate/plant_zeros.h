#pragma once
// Right-half-plane poles and zeros of one bending plane's single-input loops at a frozen load,
// and the sensitivity floor they set for every controller.
//
// The plane's continuous truth plant at load F (planar_plant.h: A = system_matrix(F) [n x n],
// the support-force columns B_u = B(:, 0:1) [n x 2], the gauge rows C = C_out(0:1, :) [2 x n])
// splits, for a structure symmetric about midspan, into two single-input single-output loops:
//   symmetric      input u_A + u_B (b = B_u (1, 1)^T), output eps_1 + eps_2 (c = (1, 1) C)
//   antisymmetric  input u_A - u_B (b = B_u (1, -1)^T), output eps_1 - eps_2 (c = (1, -1) C)
// (exactly decoupled when the plane is symmetric; otherwise these are still the two channels
// reported). The symmetric one carries the first, symmetric bending mode.
//
// Zeros: the finite generalized eigenvalues s of the Rosenbrock system pencil
//   [A  b; c  0] v = s [I  0; 0  0] v
// (LAPACK dggevx with balancing of the pencil; b and c scaled to ||A||_1 first, which does not
// move the zeros), i.e. the invariant zeros of (A, b, c, 0). An eigenvalue is finite when
// |alpha / beta| < 1e3 ||A||_1 (the infinite ones come out at ~1e16 ||A||_1). A right-half-plane
// zero within 1e-3 relative of a right-half-plane pole that the channel does not see (below) is
// that mode's decoupling zero (the antisymmetric loop and the symmetric mode 1; QZ gives it to
// ~1e-5 relative) and is dropped.
// Poles: the eigenvalues of A with Re s > 0 that the channel both excites and sees: with unit
// right and left eigenvectors v, w, the residue measure |c v| |w^H b| / (|w^H v| ||c|| ||b||) of
// the channel at least 1e-6 of the larger of the two channels' measures (under exact symmetry
// the other channel's is rounding, ~1e-13).
//
// Sensitivity floor (for any stabilising controller of the channel, at plant input or output):
//   ||S||_inf >= max_j prod_i |z_j + conj(p_i)| / |z_j - p_i|  *  prod_i exp(Re(p_i) tau)
// over the channel's RHP zeros z_j and RHP poles p_i, with tau the loop's delay. The zero-pole
// factor is Skogestad & Postlethwaite, Multivariable Feedback Control, 2nd ed. (2005),
// Theorem 5.3 (the interpolation S(z_j) = 1 with the RHP poles' Blaschke product); the factor
// exp(p tau) is the delay's, as in S&P §5.9 (a delay with a RHP pole: ||T||_inf >= e^{p theta});
// in discrete time the same interpolation (S = 1 at z = infinity for a strictly proper loop, S = 0
// at e^{pT}) gives ||S||_inf >= |e^{pT}| = e^{pT} exactly (Nevanlinna-Pick with two points).
// Without a RHP zero the floor is prod_i exp(Re(p_i) tau); without a RHP pole it is 1.
// tau = (computation delay + 1/2) T: the computation delay plus half a sample for the hold.
//
// Units: poles and zeros in 1/s (rad/s for the imaginary parts), F in N, tau in s.

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "engine/simulate/planar_plant.h"

namespace buckle::simulate {

enum class Channel { symmetric, antisymmetric };
const char* to_string(Channel c);  // "symmetric" | "antisymmetric"

// The invariant zeros of (A, b, c, 0): A [n x n], b [n], c [n] (the finite generalized
// eigenvalues of the Rosenbrock pencil above), unsorted. Throws numerics::NumericalFailure if
// dggevx fails.
std::vector<std::complex<double>> invariant_zeros(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                  const Eigen::VectorXd& c);

struct ChannelPolesZeros {
  Channel channel = Channel::symmetric;
  std::vector<std::complex<double>> rhp_poles;  // [1/s] sorted by decreasing real part
  std::vector<std::complex<double>> rhp_zeros;  // [1/s] sorted by increasing real part
};

// Both channels of the plane at load F (symmetric first).
std::vector<ChannelPolesZeros> channel_poles_zeros(const PlanarPlant& plant, double F_N);

// The floor above for one channel and delay tau [s].
double sensitivity_floor(const ChannelPolesZeros& channel, double tau_s);

// tau = (delay_samples + 1/2) T [s].
double loop_delay_s(double delay_samples, double T_s);

}  // namespace buckle::simulate
