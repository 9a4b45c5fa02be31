#include "engine/numerics/dare.h"

#include <gtest/gtest.h>

#include <cmath>

namespace buckle::numerics {
namespace {

// The Riccati difference equation X <- A^T X A - A^T X B (R + B^T X B)^-1 B^T X A + Q iterated
// from X = Q converges to the stabilising solution for a stabilisable, detectable problem: an
// independent (slow) solution.
Eigen::MatrixXd riccati_iteration(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                  const Eigen::MatrixXd& R, int steps) {
  Eigen::MatrixXd X = Q;
  for (int i = 0; i < steps; ++i) {
    const Eigen::MatrixXd BXA = B.transpose() * X * A;
    Eigen::MatrixXd next = A.transpose() * X * A - BXA.transpose() * (R + B.transpose() * X * B).ldlt().solve(BXA) + Q;
    X = 0.5 * (next + next.transpose());
  }
  return X;
}

TEST(Dare, ScalarClosedForm) {
  // b^2 x^2 + (r - a^2 r - q b^2) x - q r = 0, the positive root.
  for (const double a : {0.5, 1.0, 1.7, -2.3}) {
    const double b = 0.8, q = 3.0, r = 0.7;
    const double p = r - a * a * r - q * b * b;
    const double x = (-p + std::sqrt(p * p + 4 * b * b * q * r)) / (2 * b * b);
    const DareResult d = solve_dare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                    Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    ASSERT_EQ(d.status, DareStatus::ok) << d.message;
    EXPECT_NEAR(d.X(0, 0), x, 1e-12 * x);
    EXPECT_NEAR(d.K(0, 0), b * x * a / (r + b * b * x), 1e-12 * std::abs(a));
    EXPECT_LT(std::abs(a - b * d.K(0, 0)), 1.0);
  }
}

TEST(Dare, SingularAWithDelayBuffersMatchesRiccatiIteration) {
  // An unstable oscillator with its input delayed by one sample: z = [x; u_(k-1)], A singular.
  const double c = std::cos(0.3), s = std::sin(0.3);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 1);
  A.topLeftCorner(2, 2) << 1.05 * c, 1.05 * s, -1.05 * s, 1.05 * c;
  A.block(0, 2, 2, 1) << 0.2, 1.0;
  A.block(2, 3, 1, 1) << 0.5;  // a second, unweighted state fed by the buffer
  A(2, 2) = 0.3;
  B(3, 0) = 1.0;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(4, 4);
  Q.topLeftCorner(2, 2) << 2.0, 0.3, 0.3, 1.0;
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.1);
  const DareResult d = solve_dare(A, B, Q, R);
  ASSERT_EQ(d.status, DareStatus::ok) << d.message;
  EXPECT_LT(d.relative_residual, 1e-13);
  EXPECT_LT(d.spectral_radius, 1.0);
  const Eigen::MatrixXd X = riccati_iteration(A, B, Q, R, 5000);
  EXPECT_LT((d.X - X).norm(), 1e-10 * X.norm());
  EXPECT_NEAR(dare_relative_residual(A, B, Q, R, d.X), d.relative_residual, 1e-15);
}

TEST(Dare, BadlyScaledStatesStayAccurate) {
  // States in units that differ by 1e6 (modal coordinates against forces): the pencil is balanced.
  Eigen::MatrixXd A(3, 3), B(3, 1);
  A << 0.9, 0.1, 0, -0.5, 1.05, 0.3, 0, 0, 0.2;
  B << 0, 0, 1;
  const Eigen::Vector3d D(1e-5, 1e-3, 10.0);  // physical = D x'
  const Eigen::MatrixXd Ap = D.asDiagonal() * A * D.cwiseInverse().asDiagonal(), Bp = D.asDiagonal() * B;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(3, 3);
  Q(0, 0) = 1e10;
  const Eigen::MatrixXd Qp = D.cwiseInverse().asDiagonal() * Q * D.cwiseInverse().asDiagonal() * 1e-10;
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  const DareResult d = solve_dare(Ap, Bp, Qp, R);
  ASSERT_EQ(d.status, DareStatus::ok) << d.message;
  EXPECT_LT(d.relative_residual, 1e-12);
  const Eigen::MatrixXd X = riccati_iteration(Ap, Bp, Qp, R, 20000);
  EXPECT_LT((d.X - X).norm(), 1e-8 * X.norm());
}

TEST(Dare, RefusesWhatHasNoStabilisingSolution) {
  // An unstable mode that B cannot reach.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2), B(2, 1);
  A(0, 0) = 1.5;
  A(1, 1) = 0.5;
  B << 0, 1;
  const DareResult d = solve_dare(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  EXPECT_NE(d.status, DareStatus::ok);
  EXPECT_EQ(d.X.size(), 0);
  EXPECT_FALSE(d.message.empty());
  const DareResult bad = solve_dare(A, B, Eigen::MatrixXd::Identity(2, 2), -Eigen::MatrixXd::Identity(1, 1));
  EXPECT_EQ(bad.status, DareStatus::invalid_input);
  EXPECT_EQ(solve_dare(A, B, Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(1, 1)).status,
            DareStatus::invalid_input);
}

}  // namespace
}  // namespace buckle::numerics
