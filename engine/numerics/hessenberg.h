#pragma once
// The upper Hessenberg form of a dense real matrix, kept so that one reduction serves the
// stability search twice (simulate/stability.cc): for the whole spectrum (the QR algorithm, dlahqr) and
// for inverse iteration near one eigenvalue (inverse_iteration.h), whose solves with H - sigma I
// cost O(n^2) on the Hessenberg form against O(n^3) for an LU of the dense matrix.
//
//   H = Q^T B Q      (LAPACK dgehrd: Householder reflectors, Q orthogonal; B already balanced)
//
// H has the eigenvalues of B; an eigenvector x of H is Q x of B (dormhr applies Q). The
// reduction is backward stable (H = Q^T (B + E) Q with ||E|| of the order of rounding times
// ||B||), and Q is orthogonal, so a residual ||H x - z x|| for unit x is the same for Q x and B.
//
// Solves: H - sigma I is factored by Gaussian elimination with partial pivoting between rows k
// and k+1 (column k of an upper Hessenberg matrix has its only nonzero below the diagonal in
// row k+1, the only row to eliminate): n^2 / 2 multiply-adds for the factors, as many for a
// solve (the elimination of LAPACK's dlaein, which does the same inside its fixed-shift
// inverse iteration but does not expose it). A pivot that is exactly zero (sigma an exact
// eigenvalue of a leading block) is replaced by rounding size times norm_1, as dlaein does
// with the norm of H.

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace buckle::simulate {

struct HessenbergForm {
  Eigen::MatrixXd packed;  // dgehrd's output: H on and above the first subdiagonal, Q's reflectors below
  Eigen::VectorXd tau;     // the reflectors' scalars
  int ilo = 1, ihi = 0;    // the rows and columns dgehrd reduced (1-based, as LAPACK's; all: 1..n)
  double norm_1 = 0;       // ||B||_1 of the matrix that was reduced

  int size() const { return static_cast<int>(packed.rows()); }
  // H(i, j) for i <= j + 1 (zero below the first subdiagonal).
  double h(int i, int j) const { return i <= j + 1 ? packed(i, j) : 0.0; }
  Eigen::MatrixXd hessenberg() const;  // H as a dense matrix (tests, fallbacks)
};

// dgehrd of B (rows and columns ilo..ihi, 1-based; the default: all). Throws std::runtime_error
// if LAPACK reports an error.
HessenbergForm hessenberg_form(Eigen::MatrixXd B, int ilo = 1, int ihi = -1);

// All eigenvalues of H by dlahqr on a copy (wr, wi resized to n; rows and columns outside
// ilo..ihi are left to the caller). False if dlahqr did not converge.
bool hessenberg_eigenvalues(const HessenbergForm& form, Eigen::VectorXd& wr, Eigen::VectorXd& wi);

// Q x: a vector in the coordinates of H back in those of B (dormhr).
Eigen::VectorXcd times_Q(const HessenbergForm& form, const Eigen::VectorXcd& x);

// H x (O(n^2), the Hessenberg part only; a complex x as its real and imaginary parts).
Eigen::VectorXd times_H(const HessenbergForm& form, const Eigen::VectorXd& x);
Eigen::VectorXcd times_H(const HessenbergForm& form, const Eigen::VectorXcd& x);

// LU factors of H - sigma I (Scalar = double: sigma's real part), and solves with them.
template <typename Scalar>
class ShiftedHessenbergLU {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  ShiftedHessenbergLU(const HessenbergForm& form, std::complex<double> sigma);
  // (H - sigma I)^-1 b.
  Vector solve(Vector b) const;

 private:
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> U_;  // upper triangular factor
  std::vector<Scalar> multiplier_;  // l_k: row k+1 -= l_k row k (after the swap)
  std::vector<char> swapped_;       // rows k and k+1 exchanged before eliminating column k
};

}  // namespace buckle::simulate
