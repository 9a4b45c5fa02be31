// Tests of engine/simulate/inverse_iteration: the eigenvector of a known eigenvalue.
//
// Oracles: the residual ||A v - lambda v|| (rounding level) and Eigen's EigenSolver, whose
// eigenvector must be parallel (|u^H v| = 1 for unit vectors), on a seeded random matrix with
// real and complex eigenvalues; an eigenvalue that is exact in floating point (triangular
// matrix) and the eigenvalue 0 (singular matrix), where an unshifted solve would divide by zero.

#include "engine/simulate/inverse_iteration.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace buckle::simulate
