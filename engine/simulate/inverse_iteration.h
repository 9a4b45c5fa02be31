#pragma once
// The eigenvector of a dense real matrix A for one eigenvalue lambda that is already known
// (from a QR-algorithm spectrum, stability.cc), by inverse iteration:
//
//   (A - sigma I) v_(k+1) = v_k / ||v_k||,   sigma = lambda (1 + 2^-40)   (2^-40 ||A||_1 if lambda = 0)
//
// A shift sigma within rounding of lambda makes A - sigma I nearly singular in the direction
// of the eigenvector, so one solve multiplies that component by ~1 / |lambda - sigma| over the
// others (by 1 / |mu - sigma| for every other eigenvalue mu): two solves from a start vector
// with all components equal give the eigenvector to rounding for a simple, not extremely
// ill-conditioned eigenvalue. The shift off lambda keeps the LU factor regular where lambda
// happens to be exact in floating point. Cost: one LU of n x n (complex for a complex lambda,
// real otherwise), ~1/10 of a QR-algorithm eigendecomposition with vectors of the same matrix.
//
// For eigenvalues of multiplicity > 1 the result is some vector of the invariant subspace.

#include <Eigen/Dense>
#include <complex>

namespace buckle::simulate {

// Unit 2-norm eigenvector; the residual ||A v - lambda v|| is left to the caller to check.
Eigen::VectorXcd eigenvector_for(const Eigen::MatrixXd& A, std::complex<double> lambda);

}  // namespace buckle::simulate
