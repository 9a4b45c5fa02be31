// Tests of engine/numerics/dense_eigenvalues: every eigenvalue of a dense real matrix.
//
// Oracles: matrices with a spectrum known by construction (A = V D V^-1, D block diagonal with
// real eigenvalues and 2 x 2 rotation-scaling blocks for complex pairs), Eigen's EigenSolver (an
// independent implementation of the QR algorithm) on a seeded random matrix, and a block upper
// triangular matrix whose leading triangular block dgebal isolates by permutation (its diagonal
// entries must come back exactly; dlahqr itself leaves them unset). Sizes above 75, where
// dgeev's dhseqr would switch to its multishift QR, so the sizes of the closed loops are covered.
// A family of badly scaled matrices with known spectra checks that one member's balancing
// serves another. Eigenvalues are matched one to one (greedily, nearest first).

#include "engine/numerics/dense_eigenvalues.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include "tests/support/uniform_random.h"

namespace buckle::simulate {
namespace {

// Seeded, entries uniform in [-1, 1) (tests/support/uniform_random.h).
Eigen::MatrixXd random_matrix(int n, unsigned seed) { return test::Uniform(seed).matrix(n, n); }

// Largest distance between the two spectra under a one-to-one matching that takes, for each
// eigenvalue of `a` in turn, the nearest eigenvalue of `b` not yet taken.
double matched_distance(const Eigen::VectorXcd& a, std::vector<std::complex<double>> b) {
  EXPECT_EQ(static_cast<size_t>(a.size()), b.size());
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size() && !b.empty(); ++i) {
    size_t best = 0;
    for (size_t j = 1; j < b.size(); ++j)
      if (std::abs(a(i) - b[j]) < std::abs(a(i) - b[best])) best = j;
    worst = std::max(worst, std::abs(a(i) - b[best]));
    b.erase(b.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return worst;
}

// The 2 x 2 rotation-scaling block of the pair r e^(+-i phi) at rows and columns i, i + 1 of D.
void put_pair(Eigen::MatrixXd& D, int i, double r, double phi, std::vector<std::complex<double>>& expected) {
  D(i, i) = D(i + 1, i + 1) = r * std::cos(phi);
  D(i, i + 1) = r * std::sin(phi);
  D(i + 1, i) = -r * std::sin(phi);
  expected.push_back(std::polar(r, phi));
  expected.push_back(std::polar(r, -phi));
}

std::vector<std::complex<double>> as_vector(const Eigen::VectorXcd& v) { return {v.data(), v.data() + v.size()}; }

TEST(DenseEigenvalues, AKnownSpectrumIsFound) {
  // n = 146 (the default design's loop size): 46 real eigenvalues in (-1, 1) and 50 complex
  // pairs r e^(+-i phi), clustered near the unit circle like a sampled lightly damped plant.
  const int n = 146, pairs = 50;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::complex<double>> expected;
  for (int k = 0; k < pairs; ++k) {
    const double r = 0.999 - 0.3 * unit(rng), phi = 3.1 * unit(rng) + 0.01;
    put_pair(D, 2 * k, r, phi, expected);
  }
  for (int i = 2 * pairs; i < n; ++i) {
    D(i, i) = 2.0 * unit(rng) - 1.0;
    expected.emplace_back(D(i, i), 0.0);
  }
  // V = I + random / sqrt(n) / 4: well conditioned, so the eigenvalues are well conditioned too.
  const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n) + random_matrix(n, 3) / (4.0 * std::sqrt(n));
  const Eigen::MatrixXd A = V * D * V.inverse();
  const Eigen::VectorXcd ev = dense_eigenvalues(A);
  ASSERT_EQ(ev.size(), n);
  const double d = matched_distance(ev, expected);
  std::printf("known spectrum, n = %d: largest eigenvalue error %.2e\n", n, d);
  EXPECT_LT(d, 1e-11);
}

TEST(DenseEigenvalues, ARandomMatrixGivesEigenSolversSpectrum) {
  const Eigen::MatrixXd A = random_matrix(120, 5);
  const Eigen::VectorXcd ev = dense_eigenvalues(A);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  const double d = matched_distance(ev, as_vector(es.eigenvalues()));
  std::printf("random 120 x 120 (spectral radius ~6): largest difference to EigenSolver %.2e\n", d);
  EXPECT_LT(d, 1e-11 * A.norm());
  // Complex eigenvalues come in conjugate pairs, adjacent, positive imaginary part first.
  int complex = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (ev(i).imag() <= 0) continue;
    ++complex;
    ASSERT_LT(i + 1, ev.size());
    EXPECT_EQ(ev(i + 1), std::conj(ev(i))) << i;
  }
  EXPECT_GT(complex, 10);
}

TEST(DenseEigenvalues, EigenvaluesIsolatedByBalancingAreReturned) {
  // [T X; 0 B] with T upper triangular 5 x 5: dgebal's permutation isolates T's diagonal (its
  // columns have no entries below the diagonal), so the QR algorithm sees only B.
  const int t = 5, b = 90;
  Eigen::MatrixXd A = random_matrix(t + b, 9);
  A.bottomLeftCorner(b, t).setZero();
  for (int j = 0; j < t; ++j)
    for (int i = j + 1; i < t; ++i) A(i, j) = 0.0;
  const Eigen::VectorXd diagonal = (Eigen::VectorXd(t) << 3.5, -2.25, 0.125, 7.0, -0.5).finished();
  A.topLeftCorner(t, t).diagonal() = diagonal;
  std::vector<std::complex<double>> expected = as_vector(Eigen::EigenSolver<Eigen::MatrixXd>(
                                                             A.bottomRightCorner(b, b), false)
                                                             .eigenvalues());
  for (int i = 0; i < t; ++i) expected.emplace_back(diagonal(i), 0.0);
  const Eigen::VectorXcd ev = dense_eigenvalues(A);
  EXPECT_LT(matched_distance(ev, expected), 1e-11 * A.norm());
  for (int i = 0; i < t; ++i) {  // exactly: they are copied, not computed
    bool found = false;
    for (Eigen::Index k = 0; k < ev.size(); ++k) found = found || ev(k) == std::complex<double>(diagonal(i), 0.0);
    EXPECT_TRUE(found) << diagonal(i);
  }
}

TEST(DenseEigenvalues, OneBalancingServesAFamilyOfMatrices) {
  // A family like the loops of one stability search: A(t) = S V D(t) V^-1 S^-1 with a known
  // spectrum D(t) (pairs r e^(+-i phi(t)) near the unit circle, real eigenvalues) and a bad
  // diagonal scaling S (entries 2^-20 .. 2^20, so the unbalanced matrix has entries from
  // ~1e-12 to ~1e12). The scaling of A(0) balances A(1): every eigenvalue of A(1) comes back
  // to the same accuracy as with A(1)'s own balancing, and better than without any (the scale
  // vector of ones).
  const int n = 120, pairs = 40;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> radius, angle, real;
  for (int k = 0; k < pairs; ++k) {
    radius.push_back(0.999 - 0.3 * unit(rng));
    angle.push_back(3.0 * unit(rng) + 0.05);
  }
  for (int i = 2 * pairs; i < n; ++i) real.push_back(1.8 * unit(rng) - 0.9);
  const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n) + random_matrix(n, 4) / (4.0 * std::sqrt(n));
  const Eigen::MatrixXd V_inv = V.inverse();
  Eigen::VectorXd S(n);
  for (int i = 0; i < n; ++i) S(i) = std::ldexp(1.0, static_cast<int>(std::lround(40.0 * unit(rng))) - 20);
  auto member = [&](double t, std::vector<std::complex<double>>& expected) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
    expected.clear();
    for (int k = 0; k < pairs; ++k) {
      const double r = radius[k] * (1.0 + 0.001 * t), phi = angle[k] * (1.0 + 0.05 * t);
      put_pair(D, 2 * k, r, phi, expected);
    }
    for (int i = 2 * pairs; i < n; ++i) {
      D(i, i) = real[i - 2 * pairs] * (1.0 - 0.1 * t);
      expected.emplace_back(D(i, i), 0.0);
    }
    return Eigen::MatrixXd(S.asDiagonal() * V * D * V_inv * S.cwiseInverse().asDiagonal());
  };
  std::vector<std::complex<double>> expected0, expected1;
  const Eigen::MatrixXd A0 = member(0.0, expected0), A1 = member(1.0, expected1);
  const Eigen::VectorXd scale = balancing_scale(A0);
  for (Eigen::Index i = 0; i < scale.size(); ++i) {  // powers of two: the similarity is exact
    int e = 0;
    EXPECT_EQ(std::frexp(scale(i), &e), 0.5) << i;
  }
  EXPECT_EQ(balanced(A1, scale), scale.cwiseInverse().asDiagonal() * A1 * scale.asDiagonal());
  const double shared = matched_distance(dense_eigenvalues(A1, scale), expected1);
  const double own = matched_distance(dense_eigenvalues(A1), expected1);
  const double none = matched_distance(dense_eigenvalues(A1, Eigen::VectorXd::Ones(n)), expected1);
  std::printf("family member t = 1, eigenvalue error: A(0)'s balancing %.2e, its own %.2e, none %.2e\n", shared, own,
              none);
  EXPECT_LT(shared, 1e-10);
  EXPECT_LT(shared, 10 * own + 1e-13);
  EXPECT_GT(none, 100 * shared);
  EXPECT_THROW(dense_eigenvalues(A1, Eigen::VectorXd::Ones(n - 1)), std::invalid_argument);
}

TEST(DenseEigenvalues, TinyAndNonSquareMatrices) {
  EXPECT_EQ(dense_eigenvalues(Eigen::MatrixXd(0, 0)).size(), 0);
  const Eigen::VectorXcd one = dense_eigenvalues(Eigen::MatrixXd::Constant(1, 1, -4.5));
  ASSERT_EQ(one.size(), 1);
  EXPECT_EQ(one(0), std::complex<double>(-4.5, 0.0));
  Eigen::Matrix2d rotation;
  rotation << 0.0, -2.0, 2.0, 0.0;  // eigenvalues +-2i
  const Eigen::VectorXcd pair = dense_eigenvalues(rotation);
  ASSERT_EQ(pair.size(), 2);
  EXPECT_NEAR(std::abs(pair(0) - std::complex<double>(0.0, 2.0)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(pair(1) - std::complex<double>(0.0, -2.0)), 0.0, 1e-15);
  EXPECT_THROW(dense_eigenvalues(Eigen::MatrixXd::Zero(3, 4)), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::simulate
