#pragma once
// The eigenvector of a dense real matrix A for one eigenvalue lambda that is already known
// (from a QR-algorithm spectrum, simulate/stability.cc), by inverse iteration:
//
//   (A - sigma I) v_(k+1) = v_k / ||v_k||,   sigma = lambda (1 + 2^-40)   (2^-40 ||A||_1 if lambda = 0)
//
// A shift sigma within rounding of lambda makes A - sigma I nearly singular in the direction
// of the eigenvector, so one solve multiplies that component by ~1 / |lambda - sigma| over the
// others (by 1 / |mu - sigma| for every other eigenvalue mu): two solves from a start vector
// with all components equal give the eigenvector to rounding for a simple, not extremely
// ill-conditioned eigenvalue. The shift off lambda keeps the LU factor regular where lambda
// happens to be exact in floating point.
//
// All iterations run on the upper Hessenberg form H = Q^T A Q (hessenberg.h): a factorization
// of H - sigma I and a solve cost O(n^2) (complex for a complex shift, real otherwise), so the
// cost is that of the reduction (dgehrd, O(n^3)), which the stability search computes once per
// loop for the whole spectrum anyway. A vector
// of H is one of A as Q x. For eigenvalues of multiplicity > 1 the result is some vector of the
// invariant subspace.

#include <Eigen/Dense>
#include <complex>

#include "engine/numerics/hessenberg.h"

namespace buckle::simulate {

// Unit 2-norm eigenvector (A balanced first: dgebal's scaling, dense_eigenvalues.h); the residual
// ||A v - lambda v|| is left to the caller to check.
Eigen::VectorXcd eigenvector_for(const Eigen::MatrixXd& A, std::complex<double> lambda);
// The same for H of a Hessenberg form, in H's coordinates (times_Q gives A's).
Eigen::VectorXcd eigenvector_for(const HessenbergForm& form, std::complex<double> lambda);

// The eigenvalue of A nearest to a predicted sigma that is only approximate (the stability
// search's shortcut, simulate/stability.cc), with its eigenvector: inverse iteration from a start vector
// of ones,
//
//   v <- (A - sigma I)^-1 v / ||v||,   z = v^H A v  (Rayleigh quotient, ||v|| = 1),
//
// until the residual ||A v - z v|| <= tolerance ||A||_1. Then z is an exact eigenvalue of
// A + dA with ||dA||_2 = residual (dA = -r v^H), the kind of guarantee the QR algorithm gives
// for its whole spectrum. With a fixed shift the eigenvalue nearest sigma dominates by
// |z' - sigma| / |z - sigma| per step (z' the next nearest); a round of steps_per_round steps
// that does not converge is followed by one with the Rayleigh quotient as the shift (a new
// factorization, O(n^2) on the Hessenberg form; at most `rounds` in all). Two steps per round
// let the first shift pull towards the eigenvalue nearest it before the Rayleigh quotient takes
// over (which then converges quadratically or faster). Measured on the default design's loop
// at 3750 N from the critical eigenvalue at 4000 N (the search's first bisection trial):
// rounds of 2 steps converge after 9 solves, of 1 step after 8, of 4 steps after 13; why not
// fewer, longer rounds: 3 rounds of 4 steps do not converge there. A sigma between two
// eigenvalues, or a real sigma between a complex pair, may not converge (converged = false).
// A real sigma iterates in real arithmetic.
inline constexpr int kNearestRounds = 8, kNearestStepsPerRound = 2;
struct NearestEigenpair {
  std::complex<double> value;
  Eigen::VectorXcd vector;     // unit 2-norm
  double residual = 0;         // ||A v - z v||
  int steps = 0;               // solves, over all rounds
  bool converged = false;
};
NearestEigenpair eigenpair_near(const Eigen::MatrixXd& A, std::complex<double> sigma, double tolerance = 1e-12,
                                int rounds = kNearestRounds, int steps_per_round = kNearestStepsPerRound);
// The same on a Hessenberg form (vector in H's coordinates) with an absolute bound on the
// residual ||H v - z v|| (the stability search: 1e-12 ||B||_1 of the matrix it reduced).
NearestEigenpair eigenpair_near(const HessenbergForm& form, std::complex<double> sigma, double residual_bound,
                                int rounds = kNearestRounds, int steps_per_round = kNearestStepsPerRound);

}  // namespace buckle::simulate
