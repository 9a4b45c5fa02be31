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
// Zeros: the pencil of the full plane (the Rosenbrock system matrix [A b; c 0] - s [I 0; 0 0],
// invariant_zeros below, LAPACK dggevx) gives the structure's zero near 1800 1/s only to ~1e-3
// relative at N = 35 (3e-4 at 1.5 F_cr, 1.3e-3 at 2.0 F_cr) and wrong zeros at N = 71: ||A||_1 (the spring and extension modes, MHz)
// grows with the mesh and the pencil's rounding with it; Octave's zero() (SLICOT AB08ND) errs
// by ~1e-4 at N = 35. So the zeros come from the plane's low-frequency model instead: with
// A = V diag(lambda) V^-1 (all modes), the modes with |lambda| < 1e6 rad/s whose residue
// r_i = (c v_i)(V^-1 b)_i is above 1e-9 of the largest (a mode the channel does not see leaves
// no decoupling zero), and the static response of all the others as a feedthrough
//   G_r(s) = d + sum_i r_i / (s - lambda_i),   d = G(0) + sum_i r_i / lambda_i,  G(0) = -c A^-1 b
// whose zeros are the eigenvalues of diag(lambda_i) - 1 r^T / d (exact at s = 0 and for the kept
// modes; the static approximation of a dropped mode errs by (s / omega)^2 of its part). Every
// RHP zero below 1e5 1/s is then refined by the secant method on the full plane's
// G(s) = c (sI - A)^-1 b (an LU solve; that agrees with a long-double evaluation to 1e-12 at
// the zero), the model's value kept where the iteration leaves 1 % of it. The zero comes out
// mesh-converged: 1821.0 / 1821.6 / 1821.4 1/s at N = 35 / 51 / 71 (1.5 F_cr, the paper beam).
// A RHP zero within 1e-3 relative of a RHP pole the channel does not see (below) is that mode's
// decoupling zero and is dropped (a safeguard; the residue threshold removes such modes first).
// Poles: the eigenvalues of A with Re s > 0 that the channel both excites and sees: with unit
// right and left eigenvectors v, w, the residue measure |c v| |w^H b| / (|w^H v| ||c|| ||b||) of
// the channel at least 1e-6 of the larger of the two channels' measures (under exact symmetry
// the other channel's is rounding, ~1e-13).
//
// Sensitivity floor (the lower bound on ||S||_inf this analysis uses, at plant input or output):
//   floor = max_j prod_i |z_j + conj(p_i)| / |z_j - p_i|  *  prod_i exp(Re(p_i) tau)
// over the channel's RHP zeros z_j and RHP poles p_i, with tau the loop's delay. The zero-pole
// factor alone is a bound for every stabilising controller: Skogestad & Postlethwaite,
// Multivariable Feedback Control, 2nd ed. (2005), Theorem 5.3 (S(z_j) = 1 with the RHP poles'
// Blaschke product). The delay factor alone is one too: in discrete time S = 1 at z = infinity
// for a strictly proper loop and S = 0 at e^{pT}, and the Nevanlinna-Pick condition for these
// two points gives ||S||_inf >= e^{pT} (the continuous analogue with the delay tau; S&P §5.9 has
// the delay's e^{p theta} in the bound on T). Their product is the combined bound used for this
// loop outside buckle (3.4 at 1.5 F_cr for one sample of delay at 10 kHz, which this code
// reproduces); it is not derived here, and is reported as such.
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

// The invariant zeros of (A, b, c, 0): A [n x n], b [n], c [n]: the finite generalized
// eigenvalues s of [A b; c 0] v = s [I 0; 0 0] v (dggevx with balancing, b and c scaled to
// ||A||_1 first, finite where |alpha / beta| < 1e3 ||A||_1), unsorted. For well-scaled systems;
// the plane's zeros are not taken from it (above). Throws numerics::NumericalFailure if dggevx
// fails.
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
