// Tests of engine/numerics/hessenberg: the Hessenberg form, its back-transformation, and the
// solves with H - sigma I that inverse iteration runs on it.
//
// Oracles: the similarity itself (B Q = Q H, column by column through times_Q), Eigen's
// EigenSolver spectrum of B, dense products and Eigen's dense LU solve of H - sigma I, and the
// residual of a solve where the shift makes a pivot exactly zero.

#include "engine/numerics/hessenberg.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/uniform_random.h"

namespace buckle::simulate {
namespace {

Eigen::MatrixXd random_matrix(int n, unsigned seed) { return test::Uniform(seed).matrix(n, n); }

TEST(Hessenberg, TheFormIsSimilarToTheMatrixAndHasItsEigenvalues) {
  const int n = 70;
  const Eigen::MatrixXd B = random_matrix(n, 11);
  const HessenbergForm f = hessenberg_form(B);
  const Eigen::MatrixXd H = f.hessenberg();
  for (int j = 0; j < n; ++j)
    for (int i = j + 2; i < n; ++i) ASSERT_EQ(H(i, j), 0.0);
  EXPECT_DOUBLE_EQ(f.norm_1, B.cwiseAbs().colwise().sum().maxCoeff());
  // B Q e_j = Q H e_j for every column: Q applied by times_Q (dormhr).
  double worst = 0;
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXcd e = Eigen::VectorXcd::Unit(n, j);
    const Eigen::VectorXcd q = times_Q(f, e);
    EXPECT_NEAR(q.norm(), 1.0, 1e-13);  // Q orthogonal
    const Eigen::VectorXcd lhs = B.cast<std::complex<double>>() * q;
    const Eigen::VectorXcd rhs = times_Q(f, H.cast<std::complex<double>>().col(j));
    worst = std::max(worst, (lhs - rhs).norm());
  }
  EXPECT_LT(worst, 1e-13 * f.norm_1);
  // The QR algorithm on the form against EigenSolver on B.
  Eigen::VectorXd wr, wi;
  ASSERT_TRUE(hessenberg_eigenvalues(f, wr, wi));
  const Eigen::VectorXcd expected = Eigen::EigenSolver<Eigen::MatrixXd>(B, false).eigenvalues();
  for (int k = 0; k < n; ++k) {
    const std::complex<double> z(wr(k), wi(k));
    EXPECT_LT((expected.array() - z).abs().minCoeff(), 1e-11 * f.norm_1) << z;
  }
  // The form is left as it was (dlahqr works on a copy).
  EXPECT_EQ(f.hessenberg(), H);
}

TEST(Hessenberg, ProductsAndShiftedSolvesMatchDenseOnes) {
  const int n = 50;
  const HessenbergForm f = hessenberg_form(random_matrix(n, 5));
  const Eigen::MatrixXd H = f.hessenberg();
  const Eigen::VectorXd x = random_matrix(n, 6).col(0);
  const Eigen::VectorXcd xc = x.cast<std::complex<double>>() + std::complex<double>(0, 1) * random_matrix(n, 7).col(0);
  EXPECT_LT((times_H(f, x) - H * x).norm(), 1e-13 * x.norm() * f.norm_1);
  EXPECT_LT((times_H(f, xc) - H.cast<std::complex<double>>() * xc).norm(), 1e-13 * xc.norm() * f.norm_1);

  for (const std::complex<double> sigma : {std::complex<double>(0.3, 0.0), std::complex<double>(-1.2, 2.5)}) {
    const Eigen::MatrixXcd shifted = H.cast<std::complex<double>>() - sigma * Eigen::MatrixXcd::Identity(n, n);
    const Eigen::VectorXcd dense = shifted.partialPivLu().solve(xc);
    const Eigen::VectorXcd ours = ShiftedHessenbergLU<std::complex<double>>(f, sigma).solve(xc);
    EXPECT_LT((ours - dense).norm(), 1e-11 * dense.norm()) << sigma;
    EXPECT_LT((shifted * ours - xc).norm(), 1e-12 * f.norm_1 * ours.norm()) << sigma;
    if (sigma.imag() == 0.0) {  // real arithmetic for a real shift
      const Eigen::MatrixXd real_shifted = H - sigma.real() * Eigen::MatrixXd::Identity(n, n);
      const Eigen::VectorXd real_ours = ShiftedHessenbergLU<double>(f, sigma).solve(x);
      EXPECT_LT((real_shifted * real_ours - x).norm(), 1e-12 * f.norm_1 * real_ours.norm());
    }
  }
}

TEST(Hessenberg, TheSolveNeedsItsRowExchanges) {
  // The cyclic shift (ones below the diagonal and in the top right corner) is Hessenberg with a
  // zero diagonal: every column's pivot is its subdiagonal entry, so without the exchange of
  // rows k and k+1 the elimination would divide by zero. C is orthogonal: C^-1 b = C^T b exactly.
  const int n = 6;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k + 1 < n; ++k) C(k + 1, k) = 1.0;
  C(0, n - 1) = 1.0;
  const HessenbergForm f = hessenberg_form(C);
  ASSERT_EQ(f.hessenberg(), C);  // already Hessenberg: the reflectors are the identity
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 6.0);
  const Eigen::VectorXd x = ShiftedHessenbergLU<double>(f, 0.0).solve(b);
  EXPECT_EQ(x, C.transpose() * b);
}

TEST(Hessenberg, AnExactlySingularShiftStillGivesAFiniteSolve) {
  // Upper triangular (already Hessenberg, no reflectors): the shift 2 equals H(1, 1), so the
  // elimination meets a zero pivot, which is replaced by rounding size times ||H||_1. The solve is
  // finite and huge in the direction of the eigenvector of 2 (inverse iteration's point).
  Eigen::MatrixXd T(3, 3);
  T << 1, 4, 5,
       0, 2, 6,
       0, 0, 3;
  const HessenbergForm f = hessenberg_form(T);
  const Eigen::VectorXd x = ShiftedHessenbergLU<double>(f, 2.0).solve(Eigen::Vector3d(1, 1, 1));
  ASSERT_TRUE(x.allFinite());
  EXPECT_GT(x.norm(), 1e10);
  // The eigenvector of T for 2, (4, 1, 0) / sqrt(17), mapped by Q (the identity here up to signs).
  const Eigen::VectorXcd v = times_Q(f, x.cast<std::complex<double>>().normalized());
  const Eigen::VectorXcd residual = T.cast<std::complex<double>>() * v - 2.0 * v;
  EXPECT_LT(residual.norm(), 1e-9);
}

TEST(Hessenberg, EmptyAndNonSquareMatrices) {
  const HessenbergForm empty = hessenberg_form(Eigen::MatrixXd(0, 0));
  Eigen::VectorXd wr, wi;
  EXPECT_TRUE(hessenberg_eigenvalues(empty, wr, wi));
  EXPECT_EQ(wr.size(), 0);
  EXPECT_THROW(hessenberg_form(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(times_Q(hessenberg_form(Eigen::MatrixXd::Identity(2, 2)), Eigen::VectorXcd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace buckle::simulate
