// Tests of engine/model/sparse_eigen: shift-invert Lanczos (Spectra + CHOLMOD) for the lowest
// eigenpairs of K x = lambda B x, against closed forms (diagonal pencil, 1-D Laplacian) and
// against the dense reference solver on the paper's model.

#include "engine/model/sparse_eigen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "engine/model/fe_model.h"
#include "tests/model/model_test_cases.h"
#include "tests/support/matrix_compare.h"

namespace buckle::model {
namespace {

using test::kEps;

SparseMatrix diagonal(const Eigen::VectorXd& d) {
  SparseMatrix S(d.size(), d.size());
  for (int i = 0; i < d.size(); ++i) S.insert(i, i) = d(i);
  S.makeCompressed();
  return S;
}

// Distance between two vectors up to sign, relative to the second.
double up_to_sign(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::min((a - b).norm(), (a + b).norm()) / b.norm();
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
    EXPECT_LT(up_to_sign(e.vectors.col(j - 1), v), 1e-9) << j;
  }
  // Largest eigenvalue 2 - 2 cos(60 pi / 61) (Lanczos tolerance 1e-10 there).
  const double top = 2 - 2 * std::cos(n * std::numbers::pi / (n + 1));
  EXPECT_NEAR(largest_generalized_eigenvalue(K, B), top, 1e-9 * top);
}

struct PencilCase {
  const char* name;
  bool buckling;  // K_e x = F K_g x, else K_e x = omega^2 M x
  int count;
};

void PrintTo(const PencilCase& c, std::ostream* os) { *os << c.name; }

class SparseVsDense : public ::testing::TestWithParam<PencilCase> {};

TEST_P(SparseVsDense, AgreeOnThePaperModel) {
  // Plane y of the paper model (N = 35, 70 DOFs), where every eigenvalue is simple.
  // Values: Lanczos 1e-12 relative; dense error ~ eps lambda_j / lambda_1 (the dense solver
  // works on mu = 1/lambda, absolute error eps mu_max) ~ 1e-14 for the lowest 6: 1e-10 relative.
  // Vectors up to sign: sin(angle) <= residual / relative gap, gaps >= 50 % here: 1e-8.
  // Both are B-normalised (1e-12; the dense vectors pass through one triangular solve).
  const PencilCase c = GetParam();
  const FeModel m = assemble_fe_model(test::paper_parameters());
  const PlaneModel plane = extract_plane(m, Plane::y);
  const SparseMatrix& B = c.buckling ? plane.K_g : plane.M;
  const GeneralizedEigenpairs s = lowest_generalized_eigenpairs(plane.K_e, B, c.count);
  const GeneralizedEigenpairs d =
      lowest_generalized_eigenpairs_dense(Eigen::MatrixXd(plane.K_e), Eigen::MatrixXd(B), c.count);
  ASSERT_EQ(s.values.size(), c.count);
  ASSERT_EQ(d.values.size(), c.count);
  const Eigen::MatrixXd Bd(B), Kd(plane.K_e);
  for (int j = 0; j < c.count; ++j) {
    EXPECT_NEAR(s.values(j), d.values(j), 1e-10 * d.values(j)) << c.name << " " << j;
    if (j > 0) {
      EXPECT_GT(s.values(j), s.values(j - 1) * 1.5) << "simple, well separated";
    }
    EXPECT_LT(up_to_sign(s.vectors.col(j), d.vectors.col(j)), 1e-8) << c.name << " " << j;
    // The sign convention makes both solvers return the same vector, not just up to sign.
    EXPECT_LT((s.vectors.col(j) - d.vectors.col(j)).cwiseAbs().maxCoeff() / d.vectors.col(j).cwiseAbs().maxCoeff(), 1e-8)
        << c.name << " " << j;
    for (const GeneralizedEigenpairs* e : {&s, &d}) {
      const Eigen::VectorXd x = e->vectors.col(j);
      EXPECT_NEAR(x.dot(Bd * x), 1.0, 1e-12);
      // Same sign convention (sparse_eigen.h): sum_i (i + 1) x_i > 0.
      EXPECT_GT((Eigen::VectorXd::LinSpaced(x.size(), 1.0, static_cast<double>(x.size()))).dot(x), 0.0);
      // Residual relative to ||K x||: 1e-10 (as in buckling_test).
      EXPECT_LT((Kd * x - e->values(j) * Bd * x).norm() / (Kd * x).norm(), 1e-10);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Pencils, SparseVsDense,
                         ::testing::Values(PencilCase{"modes", false, 6}, PencilCase{"buckling", true, 4}),
                         [](const auto& info) { return std::string(info.param.name); });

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
