#pragma once
// All eigenvalues of a dense real n x n matrix, without eigenvectors (the stability scan's
// spectra, simulate/stability.cc: ~150-state closed loops, 10 for the default design's F_max_eigen).
//
// LAPACK, the steps of dgeev without vectors, but with the double-shift QR algorithm called
// directly:
//   dgebal ('B': permutation and diagonal scaling by powers of two, exact),
//   dgehrd (Householder reduction to upper Hessenberg form, hessenberg.h),
//   dlahqr (Francis double-shift QR on the Hessenberg matrix, eigenvalues only).
// Why not dgeev itself: it reaches the QR algorithm through dhseqr, which for n > 75 switches to
// the multishift QR with aggressive early deflation (dlaqr0); on these ~150-state loops that is
// ~10 % slower than dlahqr, with spectral radii equal within 1.3e-14 (README, Performance).
// Should dlahqr fail to converge (info > 0), the spectrum comes from dgeev instead.
//
// Balancing once for many matrices: the loops of one stability search differ only in their load, so
// one diagonal scaling D (dgebal 'S' of the first loop) balances them all as well, and dgebal's
// sweeps of row and column norms (~7 % of a spectrum, README) run once per search instead of once
// per loop; the spectral radii of the default design's loop at 0-5000 N with the scaling of 0 N
// against each loop's own balancing differ by at most 4e-14. A similarity by powers of two is
// exact: the scaling changes only the rounding of the QR iterations, never the eigenvalues.
//
// Eigenvalues come in LAPACK's order; complex pairs are adjacent, positive imaginary part first.

#include <Eigen/Dense>

#include "engine/numerics/hessenberg.h"

namespace buckle::simulate {

Eigen::VectorXcd dense_eigenvalues(Eigen::MatrixXd A);

// The diagonal d (powers of two) of dgebal's scaling D of A (job 'S', no permutation): the
// balanced matrix is D^-1 A D.
Eigen::VectorXd balancing_scale(Eigen::MatrixXd A);

// D^-1 A D for D = diag(scale) (exact for powers of two).
Eigen::MatrixXd balanced(const Eigen::MatrixXd& A, const Eigen::VectorXd& scale);

// All eigenvalues of A balanced by a given scaling (balancing_scale of a matrix like A) instead
// of its own: dgehrd and dlahqr on D^-1 A D (dgeev on A should dlahqr fail).
Eigen::VectorXcd dense_eigenvalues(const Eigen::MatrixXd& A, const Eigen::VectorXd& scale);

// The same from a Hessenberg form already computed (hessenberg_form of the balanced A; the
// stability search keeps it for inverse iteration): dlahqr, or dgeev on A should it fail.
Eigen::VectorXcd eigenvalues_of(const HessenbergForm& form, const Eigen::MatrixXd& A);

}  // namespace buckle::simulate
