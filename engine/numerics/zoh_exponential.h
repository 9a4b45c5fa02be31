#pragma once
// Exact zero-order-hold maps of x' = A x + B w with w held over one period T:
//
//   x(t + T) = E x(t) + G w,   [E G; 0 I] = expm([A B; 0 0] T)   (Van Loan 1978)
//
// computed by scaling and squaring with the degree-13 Pade approximant r13 (Higham 2005, "The
// scaling and squaring method for the matrix exponential revisited": coefficients b_0..b_13),
// with the squaring count of Al-Mohy & Higham 2009 ("A new scaling and squaring algorithm for
// the matrix exponential", Algorithm 5.1, as scipy.linalg.expm): s from
// eta = min(max(d6, d8), max(d8, d10)), d_k = ||Z^k||_1^(1/k) (d8, d10 by their
// submultiplicative upper bounds from Z^2, Z^4, Z^6), 2^-s eta <= theta_13 = 4.25, plus
// ell(2^-s Z) extra squarings if r13's error bound needs them. For a non-normal Z this takes
// fewer squarings than ||Z||_1 alone (the 2005 rule, Eigen's MatrixFunctions): the truth plant's
// ||A T||_1 = 3153 with spectral radius 1532 and eta = 1796 takes 9 instead of 10.
//
// What this adds to a generic expm of the (n + m) x (n + m) matrix Z = [A B; 0 0] T, and why
// (the truth plant's exact-ZOH families need 9 such exponentials per plane and Monte Carlo
// sample, ~half of a sample's time):
//   * Block form. Every polynomial in Z and the Pade quotient keep the form [P p; 0 c I]:
//       Z^k = [A^k, A^(k-1) B; 0, 0] T^k,
//       (V - U)^-1 (V + U) = [R, (V_A - U_A)^-1 2 u; 0, I]   (u = the B block of U),
//       [R r; 0 I]^2 = [R [R r] + [0 r]; 0 I],
//     so each product is one n x n times n x (n + m) (OpenBLAS's dgemm at 140 is ~10 % faster
//     than at 143, and the B columns ride along instead of costing thin products of their own).
//   * Kinematic rows. Rows of A with at most one non-zero entry (dr/dt = omega_s (v / omega_s)
//     for every DOF and the actuator lags, simulate/planar_plant.h: just over half the rows) are
//     multiplied as scaled row copies; only the other rows go through dgemm. This applies to
//     the products with A itself (A^2 and U = A (...)), not to its powers (which are dense).
// Cost for the 140-state truth plane: 4 products, 2 half products, one LU solve and 9
// squarings, ~15 % less time than Eigen's expm of the 143 x 143 augmented matrix (README,
// Performance). Accuracy: within 2e-12 to 6e-12 (relative to the largest entry) of a long-double
// exponential, as Eigen's double expm is (3e-12 to 7e-12): the exponential of this stiff,
// non-normal plant is that ill-conditioned; tests/numerics/zoh_exponential_test.cc.

#include <Eigen/Dense>

namespace buckle::simulate {

struct ZeroOrderHold {
  Eigen::MatrixXd E;  // [n x n]  expm(A T)
  Eigen::MatrixXd G;  // [n x m]  int_0^T expm(A s) ds B
};

// A [n x n], B [n x m] (m >= 0), T > 0 [s]. A non-finite entry in A T or B T gives E and G
// all NaN. Throws std::runtime_error if ||Z^6||_1 overflows (no squaring count exists) or the
// Pade denominator V - U comes out singular (not seen: it is well conditioned once
// 2^-s eta <= theta_13).
ZeroOrderHold zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T_s);

}  // namespace buckle::simulate
