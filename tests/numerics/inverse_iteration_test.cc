// Tests of engine/numerics/inverse_iteration: the eigenvector of a known eigenvalue.
//
// Oracles: the residual ||A v - lambda v|| (rounding level) and Eigen's EigenSolver, whose
// eigenvector must be parallel (|u^H v| = 1 for unit vectors), on a seeded random matrix with
// real and complex eigenvalues; an eigenvalue that is exact in floating point (triangular
// matrix) and the eigenvalue 0 (singular matrix), where an unshifted solve would divide by zero.
// eigenpair_near (an approximate shift): the eigenvalue nearest the shift from EigenSolver's
// spectrum, the residual it reports recomputed here, and shifts it must not converge from.

#include "engine/numerics/inverse_iteration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace buckle::simulate {
namespace {

Eigen::MatrixXd random_matrix(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd A(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) A(i, j) = normal(rng);
  return A;
}

double relative_residual(const Eigen::MatrixXd& A, const Eigen::VectorXcd& v, std::complex<double> lambda) {
  return (A.cast<std::complex<double>>() * v - lambda * v).norm() / (A.norm() * v.norm());
}

TEST(InverseIteration, EveryEigenvectorOfARandomMatrixIsEigenSolversUpToPhase) {
  const Eigen::MatrixXd A = random_matrix(60, 7);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  int real = 0, complex = 0;
  for (int k = 0; k < A.rows(); ++k) {
    const std::complex<double> lambda = es.eigenvalues()(k);
    (lambda.imag() == 0 ? real : complex)++;
    const Eigen::VectorXcd v = eigenvector_for(A, lambda);
    ASSERT_TRUE(v.allFinite()) << k;
    EXPECT_NEAR(v.norm(), 1.0, 1e-14);
    EXPECT_LT(relative_residual(A, v, lambda), 1e-12) << "eigenvalue " << lambda;
    const Eigen::VectorXcd u = es.eigenvectors().col(k).normalized();
    EXPECT_NEAR(std::abs(u.dot(v)), 1.0, 1e-9) << "eigenvalue " << lambda;
  }
  EXPECT_GT(real, 0);
  EXPECT_GT(complex, 0);
}

TEST(InverseIteration, AnEigenvalueExactInFloatingPointStillGivesAFiniteVector) {
  // Upper triangular: the diagonal entries are the eigenvalues, exactly; A - 2 I is singular.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A.diagonal() << 2.0, -1.0, 0.5, 3.0;
  A(0, 1) = 1.0;
  A(1, 2) = 2.0;
  A(2, 3) = -1.0;
  for (double lambda : {2.0, -1.0, 0.5, 3.0}) {
    const Eigen::VectorXcd v = eigenvector_for(A, lambda);
    ASSERT_TRUE(v.allFinite()) << lambda;
    EXPECT_LT(relative_residual(A, v, lambda), 1e-12) << lambda;
  }
  // Eigenvector of 2 (the first diagonal entry) is e_1.
  EXPECT_NEAR(std::abs(eigenvector_for(A, 2.0)(0)), 1.0, 1e-12);
}

TEST(InverseIteration, TheZeroEigenvalueOfASingularMatrix) {
  Eigen::MatrixXd A = random_matrix(8, 3);
  A.col(7) = A.col(0) - 2.0 * A.col(3);  // null vector (1, 0, 0, -2, 0, 0, 0, -1)
  const Eigen::VectorXcd v = eigenvector_for(A, 0.0);
  ASSERT_TRUE(v.allFinite());
  EXPECT_LT(relative_residual(A, v, 0.0), 1e-12);
  Eigen::VectorXd null(8);
  null << 1, 0, 0, -2, 0, 0, 0, -1;
  EXPECT_NEAR(std::abs(null.normalized().cast<std::complex<double>>().dot(v)), 1.0, 1e-10);
}

TEST(InverseIteration, FromAnApproximateShiftTheNearestEigenpairIsFound) {
  // Shifts 1 % of the gap to the next eigenvalue off every eigenvalue of a random matrix (real
  // shifts for real eigenvalues): the eigenvalue found is the one nearest the shift, to the
  // rounding of the Rayleigh quotient, and the residual reported is the true one, within the
  // requested tolerance.
  const Eigen::MatrixXd A = random_matrix(80, 3);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  const double norm_1 = A.cwiseAbs().colwise().sum().maxCoeff();
  int complex = 0;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    double gap = INFINITY;
    for (Eigen::Index j = 0; j < ev.size(); ++j)
      if (j != k) gap = std::min(gap, std::abs(ev(j) - ev(k)));
    const std::complex<double> off = ev(k).imag() == 0 ? std::complex<double>(0.01 * gap, 0)
                                                        : std::polar(0.01 * gap, 0.7);
    complex += ev(k).imag() != 0;
    const NearestEigenpair z = eigenpair_near(A, ev(k) + off);
    ASSERT_TRUE(z.converged) << ev(k);
    EXPECT_LT(std::abs(z.value - ev(k)), 1e-10 * norm_1) << ev(k);
    EXPECT_EQ(z.value.imag() == 0, ev(k).imag() == 0) << ev(k);  // real shift, real arithmetic
    const double residual = (A.cast<std::complex<double>>() * z.vector - z.value * z.vector).norm();
    EXPECT_NEAR(z.vector.norm(), 1.0, 1e-14);
    EXPECT_NEAR(residual, z.residual, 1e-14 * norm_1);
    EXPECT_LE(residual, 1e-12 * norm_1);
  }
  EXPECT_GT(complex, 20);
}

TEST(InverseIteration, AShiftWithoutANearestEigenvalueDoesNotConverge) {
  // A real shift exactly between a complex pair (real arithmetic cannot reach either member):
  // the iteration must say it did not converge rather than return a value. A rotation by 90
  // degrees has only the pair +-i; the shift 0 is equidistant from both.
  Eigen::Matrix2d rotation;
  rotation << 0.0, -1.0, 1.0, 0.0;
  const NearestEigenpair z = eigenpair_near(rotation, 0.0);
  EXPECT_FALSE(z.converged);
  EXPECT_EQ(z.steps, kNearestRounds * kNearestStepsPerRound);  // every round, to the end
  // Re-shifting to the Rayleigh quotient converges where the first shift is poor: a shift
  // halfway to the next eigenvalue of a diagonal matrix.
  const Eigen::Matrix3d D = Eigen::Vector3d(1.0, 2.0, 4.0).asDiagonal();
  const Eigen::Matrix3d Q = Eigen::Matrix3d(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  const NearestEigenpair w = eigenpair_near(Q * D * Q.transpose(), 1.45);
  ASSERT_TRUE(w.converged);
  EXPECT_NEAR(w.value.real(), 1.0, 1e-13);
}

}  // namespace
}  // namespace buckle::simulate
