// Tests of engine/numerics/zoh_exponential: [E G] = top rows of expm([A B; 0 0] T) by block
// scaling and squaring with r13, kinematic rows multiplied as row copies, and the squaring
// count of Al-Mohy & Higham 2009 (on the paper's truth plane: tests/simulate/planar_plant_test.cc).
//
// Oracle: Eigen's MatrixFunctions expm of the whole augmented matrix in long double
// (tests/numerics/zoh_reference.h), another implementation whose own error is ~2^-11 of a double
// computation's. Closed forms: the scalar case, a nilpotent Jordan block, a diagonal A.

#include "engine/numerics/zoh_exponential.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "tests/numerics/zoh_reference.h"
#include "tests/support/uniform_random.h"

namespace buckle::simulate {
namespace {

using Eigen::MatrixXd;
using test::expect_close;
using test::reference_EG;

TEST(ZeroOrderHold, RandomMatricesOfEveryNormMatchTheLongDoubleExponential) {
  // Dense random A (no single-entry rows) and a random A with zero, single-entry and dense
  // rows mixed, scaled from ||A T|| ~ 1e-3 (s = 0) to ~300; m = 0, 1 and 3 input columns.
  test::Uniform random(13);
  for (int structured = 0; structured < 2; ++structured)
    for (double scale : {1e-3, 0.5, 4.0, 30.0, 300.0})
      for (int m : {0, 1, 3}) {
        const int n = 17;
        MatrixXd A = random.matrix(n, n) * (scale / n);
        if (structured) {
          for (int i = 0; i < n; i += 3) A.row(i).setZero();                       // zero rows
          for (int i = 1; i < n; i += 3) {                                          // single entries
            const double value = A(i, (i * 7) % n);
            A.row(i).setZero();
            A(i, (i * 7) % n) = value * n;
          }
        }
        const MatrixXd B = random.matrix(n, m);
        const ZeroOrderHold z = zero_order_hold(A, B, 1.0);
        ASSERT_EQ(z.E.rows(), n);
        ASSERT_EQ(z.G.rows(), n);
        ASSERT_EQ(z.G.cols(), m);
        char what[96];
        std::snprintf(what, sizeof what, "%s A, ||A|| ~ %g, m = %d", structured ? "structured" : "dense", scale, m);
        expect_close(z, reference_EG(A, B, 1.0), 1e-13, what);
      }
}

TEST(ZeroOrderHold, ClosedForms) {
  // Scalar: E = exp(a T), G = (exp(a T) - 1) / a b. The algorithm's backward error is
  // <= u |a T| (Al-Mohy & Higham 2009), so the relative forward error of exp(x) is ~|x| u plus
  // the rounding of s squarings: tolerance 4 (1 + |a T|) eps (observed 22 eps at x = 20).
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (double a : {-3.0, -1e-3, 2.0, 40.0}) {
    const ZeroOrderHold z = zero_order_hold(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, 0.7), 0.5);
    const double tolerance = 4 * (1 + std::abs(0.5 * a)) * eps;
    EXPECT_NEAR(z.E(0, 0), std::exp(0.5 * a), tolerance * std::exp(0.5 * a)) << a;
    EXPECT_NEAR(z.G(0, 0), std::expm1(0.5 * a) / a * 0.7, tolerance * std::abs(std::expm1(0.5 * a) / a * 0.7)) << a;
  }
  // Nilpotent Jordan block (Z^6 = 0 for n = 3 with B: r13 is exact, s = 0):
  // E = I + N T + N^2 T^2 / 2, G = (T I + N T^2 / 2 + N^2 T^3 / 6) b.
  MatrixXd N = MatrixXd::Zero(3, 3);
  N(0, 1) = 1;
  N(1, 2) = 1;
  const MatrixXd b = (MatrixXd(3, 1) << 0, 0, 1).finished();
  const double T = 2.0;
  const ZeroOrderHold z = zero_order_hold(N, b, T);
  const MatrixXd E = MatrixXd::Identity(3, 3) + N * T + N * N * (T * T / 2);
  const MatrixXd G = (MatrixXd::Identity(3, 3) * T + N * (T * T / 2) + N * N * (T * T * T / 6)) * b;
  EXPECT_LE((z.E - E).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((z.G - G).cwiseAbs().maxCoeff(), 1e-15);
  // Diagonal A with a large spread (every row a single entry: no dgemm on A at all).
  const Eigen::VectorXd d = (Eigen::VectorXd(4) << -2000.0, -3.0, 0.0, 1.5).finished();
  const ZeroOrderHold zd = zero_order_hold(d.asDiagonal().toDenseMatrix(), MatrixXd::Ones(4, 2), 0.01);
  for (int i = 0; i < 4; ++i) {
    const double e = std::exp(0.01 * d(i)), g = d(i) == 0 ? 0.01 : std::expm1(0.01 * d(i)) / d(i);
    EXPECT_NEAR(zd.E(i, i), e, 1e-14 * std::max(e, 1e-300) + 1e-300) << i;
    EXPECT_NEAR(zd.G(i, 0), g, 1e-14 * g) << i;
    EXPECT_NEAR(zd.G(i, 1), g, 1e-14 * g) << i;
  }
  EXPECT_EQ((zd.E - MatrixXd(zd.E.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ZeroOrderHold, NonFiniteInputGivesNaNAndAHugeNormIsRefused) {
  MatrixXd A = MatrixXd::Identity(3, 3);
  A(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const ZeroOrderHold z = zero_order_hold(A, MatrixXd::Ones(3, 1), 1.0);
  EXPECT_TRUE(z.E.array().isNaN().all());
  EXPECT_TRUE(z.G.array().isNaN().all());
  // ||A T||^6 overflows: no squaring count exists.
  EXPECT_THROW(zero_order_hold(MatrixXd::Constant(3, 3, 1e300), MatrixXd::Ones(3, 1), 1.0), std::runtime_error);
}

}  // namespace
}  // namespace buckle::simulate
