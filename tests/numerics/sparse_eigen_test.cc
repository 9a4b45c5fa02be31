// Tests of engine/numerics/sparse_eigen: shift-invert Lanczos (Spectra + CHOLMOD) for the lowest
// eigenpairs of K x = lambda B x, against closed forms (diagonal pencil, 1-D Laplacian); against
// the dense reference solver on the paper's pencils in tests/model/fe_model_test.cc.

#include "engine/numerics/sparse_eigen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "tests/support/matrix_compare.h"

namespace buckle::model {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

SparseMatrix diagonal(const Eigen::VectorXd& d) {
  SparseMatrix S(d.size(), d.size());
  for (int i = 0; i < d.size(); ++i) S.insert(i, i) = d(i);
  S.makeCompressed();
  return S;
}

TEST(SparseEigen, DiagonalPencilWithInfiniteEigenvalues) {
  // K = diag(1..40), B = diag with zeros at every third entry: the finite eigenvalues are
  // K_ii / B_ii for B_ii != 0; B_ii = 0 gives lambda = inf, which must never be returned
  // (mu = 0 in the shift-invert pencil). Lanczos tolerance 1e-12 relative: 1e-11.
  const int n = 40;
  Eigen::VectorXd k(n), b(n);
  std::vector<double> finite;
  for (int i = 0; i < n; ++i) {
    k(i) = i + 1.0;
    b(i) = i % 3 == 0 ? 0.0 : 1.0 + 0.01 * i;
    if (b(i) != 0) finite.push_back(k(i) / b(i));
  }
  std::sort(finite.begin(), finite.end());
  const GeneralizedEigenpairs e = lowest_generalized_eigenpairs(diagonal(k), diagonal(b), 5);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(e.values(j), finite[j], 1e-11 * finite[j]) << j;
  // B-normalisation x^T B x = 1 (a few roundings: 1e-13).
  for (int j = 0; j < 5; ++j) {
    const Eigen::VectorXd x = e.vectors.col(j);
    EXPECT_NEAR(x.dot(b.asDiagonal() * x), 1.0, 1e-13);
  }
}

TEST(SparseEigen, OneDimensionalLaplacian) {
  // K = tridiag(-1, 2, -1) of size 60, B = I: lambda_j = 2 - 2 cos(j pi / 61), eigenvectors
  // sin(i j pi / 61). Lanczos relative tolerance 1e-12 (eigenvalues 1e-11); eigenvector error
  // <= residual / gap ~ 1e-12 * lambda / (lambda_2 - lambda_1) ~ 1e-12 * 4: tolerance 1e-9.
  const int n = 60;
  SparseMatrix K(n, n), B(n, n);
  for (int i = 0; i < n; ++i) {
    K.insert(i, i) = 2.0;
    if (i > 0) K.insert(i, i - 1) = -1.0;
    if (i + 1 < n) K.insert(i, i + 1) = -1.0;
    B.insert(i, i) = 1.0;
  }
  K.makeCompressed();
  B.makeCompressed();
  const GeneralizedEigenpairs e = lowest_generalized_eigenpairs(K, B, 3);
  for (int j = 1; j <= 3; ++j) {
    const double exact = 2 - 2 * std::cos(j * std::numbers::pi / (n + 1));
    EXPECT_NEAR(e.values(j - 1), exact, 1e-11 * exact);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = std::sin((i + 1) * j * std::numbers::pi / (n + 1));
    v.normalize();
    EXPECT_LT(test::distance_up_to_sign(e.vectors.col(j - 1), v), 1e-9) << j;
  }
  // Largest eigenvalue 2 - 2 cos(60 pi / 61) (Lanczos tolerance 1e-10 there).
  const double top = 2 - 2 * std::cos(n * std::numbers::pi / (n + 1));
  EXPECT_NEAR(largest_generalized_eigenvalue(K, B), top, 1e-9 * top);
}

TEST(SparseEigen, RefusesASingularStiffnessAndBadCounts) {
  // A free structure (K positive semi-definite with a rigid-body null space) must be refused,
  // not answered with garbage: K = 1-D Laplacian without its Dirichlet ends (null vector 1).
  const int n = 30;
  SparseMatrix K(n, n), B(n, n);
  for (int i = 0; i < n; ++i) {
    K.insert(i, i) = (i == 0 || i == n - 1) ? 1.0 : 2.0;
    if (i > 0) K.insert(i, i - 1) = -1.0;
    if (i + 1 < n) K.insert(i, i + 1) = -1.0;
    B.insert(i, i) = 1.0;
  }
  K.makeCompressed();
  B.makeCompressed();
  EXPECT_THROW(lowest_generalized_eigenpairs(K, B, 2), std::runtime_error);
  EXPECT_THROW(lowest_generalized_eigenpairs_dense(Eigen::MatrixXd(K), Eigen::MatrixXd(B), 2), std::runtime_error);
  const SparseMatrix I = diagonal(Eigen::VectorXd::Ones(n));
  EXPECT_THROW(lowest_generalized_eigenpairs(I, I, 0), std::invalid_argument);
  EXPECT_THROW(lowest_generalized_eigenpairs(I, I, n), std::invalid_argument);
  EXPECT_THROW(lowest_generalized_eigenpairs_dense(Eigen::MatrixXd(I), Eigen::MatrixXd(I), n), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::model
