#pragma once
// All eigenvalues of a dense real n x n matrix, without eigenvectors (the stability scan's
// spectra, stability.cc: ~150-state closed loops, 13 per F_max_eigen).
//
// LAPACK, the steps of dgeev without vectors, but with the double-shift QR algorithm called
// directly:
//   dgebal ('B': permutation and diagonal scaling by powers of two, exact),
//   dgehrd (Householder reduction to upper Hessenberg form),
//   dlahqr (Francis double-shift QR on the Hessenberg matrix, eigenvalues only).
// dgeev reaches the QR algorithm through dhseqr, which for n > 75 switches to the multishift QR
// with aggressive early deflation (dlaqr0); on these loops that is ~10 % slower than dlahqr
// (measured on the 146-state loop of the default design at 9 loads: 10.4 vs 9.4 ms median,
// 6.6 vs 6.0 ms minimum; spectral radii equal within 1.3e-14). Should dlahqr fail to converge
// (info > 0), the spectrum comes from dgeev instead.
//
// Eigenvalues come in LAPACK's order; complex pairs are adjacent, positive imaginary part first.

#include <Eigen/Dense>

namespace buckle::simulate {

Eigen::VectorXcd dense_eigenvalues(Eigen::MatrixXd A);

}  // namespace buckle::simulate
