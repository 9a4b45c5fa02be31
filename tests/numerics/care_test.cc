// Tests of the CARE solver (engine/numerics/care.h), of the kinds in docs/ARCHITECTURE.md#tests:
// closed-form answers, values from an independent tool (GNU Octave control / SLICOT,
// tests/data/care_reference.txt), residual checks, and the refusals of ill-posed problems.

#include "engine/numerics/care.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/numerics/paper_like_care.h"
#include "tests/support/balancing.h"
#include "tests/support/matrix_compare.h"
#include "tests/support/paths.h"
#include "tests/support/uniform_random.h"

namespace buckle::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---- helpers ------------------------------------------------------------------------------

using test::Uniform;

struct System {
  MatrixXd A, B, Q, R;
};

// Residual of the CARE recomputed here, independently of the solver (explicit R^-1).
double residual_of(const System& s, const MatrixXd& P) {
  const MatrixXd G = s.B * s.R.inverse() * s.B.transpose();
  const MatrixXd AtP = s.A.transpose() * P;
  const MatrixXd PGP = P * G * P;
  return (AtP + AtP.transpose() - PGP + s.Q).norm() /
         (s.Q.norm() + 2.0 * AtP.norm() + PGP.norm());
}

using test::balanced;  // Parlett-Reinsch balancing for Eigen's eigenvalue solver

// Everything status == ok promises (care.h), checked from the outside. The closed-loop poles
// are compared with Eigen's eigenvalues of the balanced A - B K to pole_tol times the spectral
// radius: same matrix, two eigenvalue codes (LAPACK dgeev vs Eigen's real Schur), so 1e-8 is
// generous for well-separated poles and loose enough for the near-repeated ones of the
// symmetric paper-like model.
void expect_valid_solution(const System& s, const CareResult& r, double residual_tol,
                           double pole_tol = 1e-8) {
  ASSERT_EQ(r.status, CareStatus::ok) << r.message;
  EXPECT_TRUE(r.message.empty());
  const Eigen::Index n = s.A.rows(), m = s.B.cols();
  ASSERT_EQ(r.P.rows(), n);
  ASSERT_EQ(r.P.cols(), n);
  ASSERT_EQ(r.K.rows(), m);
  ASSERT_EQ(r.K.cols(), n);
  EXPECT_LT(r.relative_residual, residual_tol);
  EXPECT_LT(residual_of(s, r.P), residual_tol);
  EXPECT_TRUE(r.P == r.P.transpose()) << "P must be exactly symmetric";
  // K = R^-1 B^T P: two ways of forming the same product, so a few eps.
  EXPECT_MATRIX_NEAR(r.K, MatrixXd(s.R.llt().solve(s.B.transpose() * r.P)), 1e-12, 0.0);
  // Closed loop: the solver's poles are eig(A - B K) (compared as sorted sets) and stable.
  Eigen::EigenSolver<MatrixXd> es(balanced(s.A - s.B * r.K), false);
  ASSERT_EQ(es.info(), Eigen::Success);
  ASSERT_EQ(r.closed_loop_poles.size(), n);
  auto sorted = [](Eigen::VectorXcd v) {
    std::vector<std::complex<double>> out(v.data(), v.data() + v.size());
    std::sort(out.begin(), out.end(), [](auto a, auto b) {
      return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return out;
  };
  const auto mine = sorted(r.closed_loop_poles), ref = sorted(es.eigenvalues());
  const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j) {
    EXPECT_LT(mine[j].real(), 0.0) << "closed-loop pole " << j;
    EXPECT_LT(ref[j].real(), 0.0) << "closed-loop pole " << j << " (Eigen)";
    EXPECT_LT(std::abs(mine[j] - ref[j]), pole_tol * scale) << "pole " << j;
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> ps(r.P, Eigen::EigenvaluesOnly);
  EXPECT_GE(ps.eigenvalues()(0), -1e-12 * ps.eigenvalues().cwiseAbs().maxCoeff())
      << "P must be positive semi-definite (Q >= 0 here)";
}

// A generic system of size n x m with at least one unstable open-loop eigenvalue, B dense,
// Q = C^T C + 1e-3 I, R random SPD.
System random_stabilisable(int n, int m, std::uint64_t seed) {
  Uniform u(seed);
  System s;
  s.A = u.matrix(n, n);
  // Shift so that the rightmost eigenvalue sits at +0.5: unstable, but not all of them.
  Eigen::EigenSolver<MatrixXd> es(s.A, false);
  s.A += (0.5 - es.eigenvalues().real().maxCoeff()) * MatrixXd::Identity(n, n);
  s.B = u.matrix(n, m);
  const MatrixXd C = u.matrix(std::max(1, n / 2), n);
  s.Q = C.transpose() * C + 1e-3 * MatrixXd::Identity(n, n);
  const MatrixXd M = u.matrix(m, m);
  s.R = M * M.transpose() + 0.5 * MatrixXd::Identity(m, m);
  return s;
}

// Integral-LQR design model resembling the paper's eq. (14)-(19) (paper_like_care.h).
System paper_like(double F_N) {
  const test_support::CareProblem p = test_support::paper_like_care(F_N);
  return System{p.A, p.B, p.Q, p.R};
}

MatrixXd scalar(double x) { return MatrixXd::Constant(1, 1, x); }

// ---- closed forms -------------------------------------------------------------------------

// n = m = 1: (b^2 / r) p^2 - 2 a p - q = 0, stabilising root
//   p = r (a + s) / b^2 = q / (s - a),  s = sqrt(a^2 + b^2 q / r),
// closed-loop pole a - b k = -s, k = b p / r. (The brief's "(a r + sqrt(...)) r / b^2" has one
// factor r too many: p = (a r + sqrt(a^2 r^2 + b^2 q r)) / b^2.) The second form avoids the
// cancellation for a < 0.
TEST(Care, ScalarClosedForm) {
  struct Case {
    double a, b, q, r;
  };
  for (const Case c : {Case{1, 1, 1, 1}, Case{-2, 0.5, 3, 0.1}, Case{0, 2, 1, 4},
                       Case{5, 1e-2, 1e4, 1}, Case{-1e3, 10, 1e-2, 1e2}, Case{3, -2, 7, 0.5}}) {
    SCOPED_TRACE("a = " + std::to_string(c.a) + ", b = " + std::to_string(c.b) +
                 ", q = " + std::to_string(c.q) + ", r = " + std::to_string(c.r));
    const double s = std::sqrt(c.a * c.a + c.b * c.b * c.q / c.r);
    const double p = c.a > 0 ? c.r * (c.a + s) / (c.b * c.b) : c.q / (s - c.a);
    const System sys{scalar(c.a), scalar(c.b), scalar(c.q), scalar(c.r)};
    const CareResult r = solve_care(sys.A, sys.B, sys.Q, sys.R);
    expect_valid_solution(sys, r, 1e-14);
    // A 2 x 2 Hamiltonian: rounding of a few eps; 1e-13 leaves a margin of ~100.
    EXPECT_NEAR(r.P(0, 0), p, 1e-13 * p);
    EXPECT_NEAR(r.K(0, 0), c.b * p / c.r, 1e-13 * std::abs(c.b * p / c.r));
    EXPECT_NEAR(r.closed_loop_poles(0).real(), -s, 1e-13 * s);
    EXPECT_EQ(r.closed_loop_poles(0).imag(), 0.0);
  }
}

// Unstable plant without state weight: the optimal (minimum-energy) stabilising gain mirrors
// the pole, p = 2 a r / b^2, closed loop at -a.
TEST(Care, UnstableScalarPlantWithoutStateWeightMirrorsThePole) {
  for (const double a : {2.0, 0.5, 40.0}) {
    const double b = 3.0, r = 0.7;
    const System sys{scalar(a), scalar(b), scalar(0.0), scalar(r)};
    const CareResult res = solve_care(sys.A, sys.B, sys.Q, sys.R);
    expect_valid_solution(sys, res, 1e-14);
    EXPECT_NEAR(res.P(0, 0), 2 * a * r / (b * b), 1e-13 * 2 * a * r / (b * b));
    EXPECT_NEAR(res.closed_loop_poles(0).real(), -a, 1e-13 * a);
  }
}

// A = [0 1; 0 0], B = [0; 1], Q = diag(q1, q2), R = r. With P = [p1 p2; p2 p3] eq. (24) reads
//   (1,1): q1 - p2^2 / r = 0            -> p2 = sqrt(q1 r)
//   (2,2): 2 p2 + q2 - p3^2 / r = 0     -> p3 = sqrt(r (q2 + 2 p2))
//   (1,2): p1 - p2 p3 / r = 0           -> p1 = p2 p3 / r
// K = [p2, p3] / r, closed loop s^2 + (p3 / r) s + p2 / r = 0.
TEST(Care, DoubleIntegratorClosedForm) {
  struct Case {
    double q1, q2, r;
  };
  for (const Case c : {Case{1, 1, 1}, Case{4, 0.5, 0.25}, Case{1e6, 1, 1e-2}, Case{1e-4, 0, 1},
                       Case{2, 3, 1e3}}) {
    SCOPED_TRACE("q1 = " + std::to_string(c.q1) + ", q2 = " + std::to_string(c.q2) +
                 ", r = " + std::to_string(c.r));
    const double p2 = std::sqrt(c.q1 * c.r), p3 = std::sqrt(c.r * (c.q2 + 2 * p2)),
                 p1 = p2 * p3 / c.r;
    System sys{MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 1), MatrixXd::Zero(2, 2), scalar(c.r)};
    sys.A(0, 1) = 1;
    sys.B(1, 0) = 1;
    sys.Q.diagonal() << c.q1, c.q2;
    const CareResult r = solve_care(sys.A, sys.B, sys.Q, sys.R);
    expect_valid_solution(sys, r, 1e-14);
    const MatrixXd P = (MatrixXd(2, 2) << p1, p2, p2, p3).finished();
    const MatrixXd K = (MatrixXd(1, 2) << p2 / c.r, p3 / c.r).finished();
    // 4 x 4 Hamiltonian; the q1 = 1e6 case spans 3 orders in P: 1e-12 of max|P|.
    EXPECT_MATRIX_NEAR(r.P, P, 1e-12, 0.0);
    EXPECT_MATRIX_NEAR(r.K, K, 1e-12, 0.0);
    // Closed-loop characteristic polynomial from the poles: s^2 - (l1 + l2) s + l1 l2.
    const std::complex<double> l1 = r.closed_loop_poles(0), l2 = r.closed_loop_poles(1);
    EXPECT_NEAR(-(l1 + l2).real(), p3 / c.r, 1e-12 * p3 / c.r);
    EXPECT_NEAR((l1 * l2).real(), p2 / c.r, 1e-12 * p2 / c.r);
  }
}

// ---- residual checks on generic systems ---------------------------------------------------

// Sizes 2..12, three seeds each, 1..4 inputs: observed relative residuals 3e-16 .. 2e-12 (the
// largest for n = 11 with a single input, cond(U11) ~ 2e5, where even exact Newton steps stall
// at 1e-12: rounding in forming the residual of a P spanning 7 orders is the floor); required:
// 1e-10, two orders above the largest observed.
TEST(Care, RandomStabilisableSystemsOfSize2To12) {
  double worst = 0.0;
  for (int n = 2; n <= 12; ++n) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const int m = 1 + static_cast<int>((n + seed) % std::min(n, 4));
      SCOPED_TRACE("n = " + std::to_string(n) + ", m = " + std::to_string(m) +
                   ", seed = " + std::to_string(seed));
      const System s = random_stabilisable(n, m, 1000 * n + seed);
      Eigen::EigenSolver<MatrixXd> es(s.A, false);
      ASSERT_GT(es.eigenvalues().real().maxCoeff(), 0.0) << "the plant must be unstable";
      const CareResult r = solve_care(s.A, s.B, s.Q, s.R);
      expect_valid_solution(s, r, 1e-10);
      worst = std::max(worst, r.relative_residual);
    }
  }
  std::cout << "[ info ] worst relative residual over 33 random systems: " << worst << "\n";
}

// The same input twice gives bit-identical output, also after a call of another size (the
// thread_local workspace must not leak state between calls).
TEST(Care, RepeatedCallsAreBitIdentical) {
  const System a = random_stabilisable(7, 3, 77), b = random_stabilisable(4, 2, 78);
  const CareResult r1 = solve_care(a.A, a.B, a.Q, a.R);
  const CareResult other = solve_care(b.A, b.B, b.Q, b.R);
  const CareResult r2 = solve_care(a.A, a.B, a.Q, a.R);
  ASSERT_EQ(r1.status, CareStatus::ok);
  ASSERT_EQ(other.status, CareStatus::ok);
  EXPECT_TRUE(r1.P == r2.P);
  EXPECT_TRUE(r1.K == r2.K);
  EXPECT_EQ(r1.relative_residual, r2.relative_residual);
}

// ---- ill-conditioned but solvable ---------------------------------------------------------

// A structure model in physical units: states with scales 1e-6 .. 1e3 (x = S z applied to a
// well-scaled system), Q entries from 1e12 to 1e-6. The exact answer is P = S^-1 P0 S^-1 with
// P0 of the well-scaled system. Balancing (a change of state units) makes the problem the
// well-scaled one again: small condition estimate, Schur residual at rounding level, no
// Newton step needed. Without balancing the Schur method cannot even separate the
// Hamiltonian's eigenvalues from the axis any more and refuses; at a milder spread
// (1e-3 .. 30) it still solves, and condition_estimate reports what it costs.
TEST(Care, BalancingHandlesWidelyScaledStates) {
  const System z = random_stabilisable(4, 2, 4242);
  const CareResult r0 = solve_care(z.A, z.B, z.Q, z.R);
  ASSERT_EQ(r0.status, CareStatus::ok) << r0.message;
  ASSERT_LT(r0.condition_estimate, 100.0);
  auto scaled = [&](const VectorXd& scales) {
    const MatrixXd S = scales.asDiagonal(), Sinv = scales.cwiseInverse().asDiagonal();
    return System{S * z.A * Sinv, S * z.B, Sinv * z.Q * Sinv, z.R};
  };
  auto error_in_well_scaled_units = [&](const VectorXd& scales, const MatrixXd& P) {
    const MatrixXd S = scales.asDiagonal();
    return (S * P * S - r0.P).cwiseAbs().maxCoeff() / r0.P.cwiseAbs().maxCoeff();
  };
  auto by_real = [](Eigen::VectorXcd v) {
    std::sort(v.data(), v.data() + v.size(), [](auto a, auto b) {
      return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return v;
  };
  CareOptions unbalanced;
  unbalanced.balance = false;

  {
    const VectorXd scales = (VectorXd(4) << 1e-6, 1e-4, 1.0, 1e3).finished();
    const System x = scaled(scales);
    const CareResult r = solve_care(x.A, x.B, x.Q, x.R);
    expect_valid_solution(x, r, 1e-14);
    EXPECT_EQ(r.newton_steps, 0);
    EXPECT_LT(r.schur_residual, 1e-14);
    EXPECT_LT(r.condition_estimate, 100.0);
    // The scaling itself rounds A, B, Q by eps; 1e-13 covers that times a modest condition.
    EXPECT_LT(error_in_well_scaled_units(scales, r.P), 1e-13);
    // The closed loop is similar to the well-scaled one: same poles.
    EXPECT_LT((by_real(r.closed_loop_poles) - by_real(r0.closed_loop_poles)).cwiseAbs().maxCoeff(),
              1e-12 * r0.closed_loop_poles.cwiseAbs().maxCoeff());
    const CareResult u = solve_care(x.A, x.B, x.Q, x.R, unbalanced);
    EXPECT_EQ(u.status, CareStatus::not_stabilizable) << "unbalanced: " << u.message;
    EXPECT_EQ(u.K.size(), 0);
  }
  {
    const VectorXd scales =
        (VectorXd(4) << 1e-3, std::pow(10.0, -1.5), 1.0, std::pow(10.0, 1.5)).finished();
    const System x = scaled(scales);
    CareOptions balanced_schur_only, unbalanced_schur_only = unbalanced;
    balanced_schur_only.refine_above = unbalanced_schur_only.refine_above = INFINITY;
    const CareResult r = solve_care(x.A, x.B, x.Q, x.R, balanced_schur_only);
    const CareResult u = solve_care(x.A, x.B, x.Q, x.R, unbalanced_schur_only);
    ASSERT_EQ(r.status, CareStatus::ok) << r.message;
    ASSERT_EQ(u.status, CareStatus::ok) << u.message;
    const double err_b = error_in_well_scaled_units(scales, r.P);
    const double err_u = error_in_well_scaled_units(scales, u.P);
    std::cout << "[ info ] scales 1e-3 .. 30, Schur step only: cond(U11) balanced "
              << r.condition_estimate << ", unbalanced " << u.condition_estimate
              << "; error of P balanced " << err_b << ", unbalanced " << err_u << "\n";
    EXPECT_LT(r.condition_estimate, 100.0);
    EXPECT_GT(u.condition_estimate, 1e4) << "the unbalanced condition estimate must report it";
    EXPECT_LT(err_b, 1e-13);
    EXPECT_GT(err_u, 10 * err_b);
  }
}

// Nearly unstabilisable: the unstable mode at +1 is reached only through eps. A = diag(1, -1),
// B = [eps; 1], Q = I, R = 1. With P = [a b; b c], A^T P + P A = diag(2a, -2c) and
// P G P = (P B)(P B)^T, so eq. (24) reads
//   (1,2): (eps a + b)(eps b + c) = 0,  (2,2): -2c - (eps b + c)^2 + 1 = 0,
//   (1,1): 2a - (eps a + b)^2 + 1 = 0.
// The root eps a + b = 0 gives a = -1/2 (not PSD), so eps b + c = 0: c = 1/2, b = -1 / (2 eps),
// and z = eps^2 a solves z^2 - 3z + 1/4 - eps^2 = 0, stabilising root
//   z = (3 + 2 sqrt(2 + eps^2)) / 2,  K = [(z - 1/2) / eps, 0],  closed loop
//   {1.5 - z, -1} = {-sqrt(2 + eps^2), -1}.
// P spans 1/eps^2 .. 1/2, the problem is ill-conditioned, and the solver must still solve it
// (backward stable plus one Newton step) and say so through condition_estimate.
TEST(Care, NearlyUnstabilisablePairIsSolvedAndReportedIllConditioned) {
  for (const double eps : {1e-2, 1e-4, 1e-6}) {
    SCOPED_TRACE("eps = " + std::to_string(eps));
    const System s{(MatrixXd(2, 2) << 1, 0, 0, -1).finished(),
                   (MatrixXd(2, 1) << eps, 1).finished(), MatrixXd::Identity(2, 2), scalar(1)};
    const CareResult r = solve_care(s.A, s.B, s.Q, s.R);
    expect_valid_solution(s, r, 1e-13);
    const double z = (3 + 2 * std::sqrt(2 + eps * eps)) / 2;
    const MatrixXd P = (MatrixXd(2, 2) << z / (eps * eps), -0.5 / eps, -0.5 / eps, 0.5).finished();
    // Entry by entry (they span 12 orders for eps = 1e-6). Observed: ~1e-16 .. 1e-13; the
    // bound is eps-independent rounding times the condition of this problem (~1 / eps in the
    // small entries after balancing), so 1e-9 is what we can promise for eps = 1e-6.
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        EXPECT_NEAR(r.P(i, j), P(i, j), 1e-9 * std::abs(P(i, j))) << "P(" << i << "," << j << ")";
    EXPECT_NEAR(r.K(0, 0), (z - 0.5) / eps, 1e-9 * (z - 0.5) / eps);
    EXPECT_GT(r.condition_estimate, 0.1 / eps) << "must report the ill-conditioning";
    std::cout << "[ info ] nearly unstabilisable, eps = " << eps << ": cond(U11) "
              << r.condition_estimate << ", residual " << r.relative_residual << " (Schur "
              << r.schur_residual << "), rel. error of P11 " << std::abs(r.P(0, 0) / P(0, 0) - 1)
              << ", of P22 " << std::abs(r.P(1, 1) / P(1, 1) - 1) << "\n";
  }
}

// The paper-like integral-LQR model on a gain schedule of 701 loads (0 .. 3500 N in 5 N steps,
// through the buckling load 3206 N). Its Hamiltonian has eigenvalues from 1e-3 (slow integral
// action with these weights) to 3.5e3 rad/s: the Schur residual is ~1e-9 (subspace error
// eps ||H|| / (2 * 1e-3)), the Newton step brings it to rounding level.
TEST(Care, PaperLikeModelOnA701LoadSchedule) {
  double worst = 0.0, worst_schur = 0.0, min_margin = 1.0;
  for (int k = 0; k <= 700; ++k) {
    const double F = 5.0 * k;
    SCOPED_TRACE("F = " + std::to_string(F) + " N");
    const System s = paper_like(F);
    const CareResult r = solve_care(s.A, s.B, s.Q, s.R);
    ASSERT_EQ(r.status, CareStatus::ok) << r.message;
    if (k % 50 == 0) expect_valid_solution(s, r, 1e-13);
    EXPECT_LT(r.relative_residual, 1e-13);
    EXPECT_LT(r.closed_loop_poles.real().maxCoeff(), 0.0);
    worst = std::max(worst, r.relative_residual);
    worst_schur = std::max(worst_schur, r.schur_residual);
    min_margin = std::min(min_margin, r.stability_margin);
  }
  std::cout << "[ info ] paper-like schedule: worst residual " << worst << " (Schur step alone "
            << worst_schur << "), smallest stability margin " << min_margin << "\n";
}

// ---- refusals -----------------------------------------------------------------------------

// x1' = x1 is unstable and no input reaches it (B = [0; 1], x1 does not depend on x2).
TEST(Care, UnreachableUnstableModeIsNotStabilizable) {
  const MatrixXd A = (MatrixXd(2, 2) << 1, 0, 1, -2).finished();
  const MatrixXd B = (MatrixXd(2, 1) << 0, 1).finished();
  const CareResult r = solve_care(A, B, MatrixXd::Identity(2, 2), scalar(1));
  EXPECT_EQ(r.status, CareStatus::not_stabilizable);
  EXPECT_NE(r.message.find("not stabilisable"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("lambda = 1"), std::string::npos) << r.message;
  EXPECT_EQ(r.P.size(), 0);
  EXPECT_EQ(r.K.size(), 0);
}

// Beyond the buckling load with the z-plane actuators removed: the first z mode is unstable
// and unreachable (and so are the z integrators, which put H eigenvalues at 0).
TEST(Care, PaperLikeModelWithoutZActuatorsIsNotStabilizable) {
  System s = paper_like(3500);
  s.B.col(2).setZero();
  s.B.col(3).setZero();
  const CareResult r = solve_care(s.A, s.B, s.Q, s.R);
  EXPECT_EQ(r.status, CareStatus::not_stabilizable);
  EXPECT_NE(r.message.find("not stabilisable"), std::string::npos) << r.message;
  EXPECT_EQ(r.K.size(), 0);
}

// An undamped oscillator (omega = 2) that Q does not see, next to an unstable mode that it
// does: (Q, A) is not detectable and H has eigenvalues on the imaginary axis (a 2 x 2 Jordan
// block at +-2i). Also under orthogonal changes of coordinates, where rounding usually splits
// the Jordan block off the axis by ~1e-10 ||H|| and only the eigenvalue-condition test
// (care.h, axis_factor) can tell it from a genuine slow pole. Whether a given rotation splits
// it depends on the rounding of the BLAS kernels (with OpenBLAS on an AMD EPYC 1 of the 8
// rotations keeps it on the axis, with the reference BLAS none): such a rotation must then be
// refused by the eigenvalue count, like the unrotated problem. Most rotations must exercise
// the axis test, else this test would prove nothing about it.
TEST(Care, UndetectableUndampedModeIsRefused) {
  const MatrixXd A0 = (MatrixXd(4, 4) << 0, 1, 0, 0, -4, 0, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, -1)
                          .finished();
  const MatrixXd B0 = (MatrixXd(4, 1) << 0, 1, 1, 1).finished();
  const MatrixXd Q0 = VectorXd((VectorXd(4) << 0, 0, 1, 1).finished()).asDiagonal();
  {
    const CareResult r = solve_care(A0, B0, Q0, scalar(1));
    EXPECT_EQ(r.status, CareStatus::not_stabilizable);
    EXPECT_NE(r.message.find("not detectable"), std::string::npos) << r.message;
    EXPECT_EQ(r.K.size(), 0);
  }
  int split_off_axis = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("rotation seed " + std::to_string(seed));
    Uniform u(seed);
    const MatrixXd T = Eigen::HouseholderQR<MatrixXd>(u.matrix(4, 4)).householderQ();
    const MatrixXd A = T * A0 * T.transpose(), B = T * B0, Q = T * Q0 * T.transpose();
    const CareResult r = solve_care(A, B, Q, scalar(1));
    EXPECT_EQ(r.status, CareStatus::not_stabilizable)
        << "accepted with stability margin " << r.stability_margin << ", axis clearance "
        << r.axis_clearance;
    EXPECT_EQ(r.K.size(), 0);
    if (r.message.find("eigenvalues with Re < 0 instead of") != std::string::npos) {
      EXPECT_NE(r.message.find("not detectable"), std::string::npos) << r.message;
      continue;  // the block stayed on the axis: refused by the count, as unrotated
    }
    ++split_off_axis;
    EXPECT_NE(r.message.find("cannot be told apart from the imaginary axis"), std::string::npos)
        << r.message;
    EXPECT_LT(r.axis_clearance, 1.0);
    // Why the eigenvalue-condition test is needed: without it this is a perfect-looking
    // solution (residual at rounding level, all poles "stable") of an ill-posed problem, with
    // a closed-loop pole pair at Re ~ -1e-9 (the rounding-split Jordan block).
    CareOptions no_axis_test;
    no_axis_test.axis_factor = 0.0;
    const CareResult g = solve_care(A, B, Q, scalar(1), no_axis_test);
    EXPECT_EQ(g.status, CareStatus::ok);
    EXPECT_LT(g.relative_residual, 1e-14);
    EXPECT_LT(g.stability_margin, 1e-8);
  }
  std::cout << "[ info ] rotations split off the axis by rounding: " << split_off_axis << " of 8\n";
  EXPECT_GE(split_off_axis, 6);
}

TEST(Care, InvalidInputIsRefusedWithAReason) {
  const MatrixXd A = MatrixXd::Identity(2, 2), B = MatrixXd::Ones(2, 1);
  const MatrixXd Q = MatrixXd::Identity(2, 2);
  struct Case {
    const char* what;
    MatrixXd A, B, Q, R;
    const char* expect;  // in the message
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MatrixXd A_nan = A, Q_inf = Q, Q_asym = Q;
  A_nan(1, 0) = nan;
  Q_inf(0, 0) = std::numeric_limits<double>::infinity();
  Q_asym(0, 1) = 0.5;
  const std::vector<Case> cases = {
      {"R negative", A, B, Q, scalar(-1), "R is not positive definite"},
      {"R zero", A, B, Q, scalar(0), "R is not positive definite"},
      {"R indefinite", A, MatrixXd::Ones(2, 2), Q, (MatrixXd(2, 2) << 1, 2, 2, 1).finished(),
       "R is not positive definite"},
      {"R singular to precision", A, MatrixXd::Ones(2, 2), Q,
       (MatrixXd(2, 2) << 1, 0, 0, 1e-17).finished(), "R is not positive definite"},
      {"R not symmetric", A, MatrixXd::Ones(2, 2), Q, (MatrixXd(2, 2) << 1, 0.1, 0, 1).finished(),
       "R is not symmetric"},
      {"A not square", MatrixXd::Ones(2, 3), B, Q, scalar(1), "A must be square"},
      {"A empty", MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(0, 0), scalar(1), "A must be square"},
      {"B rows", A, MatrixXd::Ones(3, 1), Q, scalar(1), "B must have as many rows"},
      {"B no columns", A, MatrixXd(2, 0), Q, MatrixXd(0, 0), "B must have as many rows"},
      {"Q size", A, B, MatrixXd::Identity(3, 3), scalar(1), "Q must be 2 x 2"},
      {"R size", A, B, Q, MatrixXd::Identity(2, 2), "R must be 1 x 1"},
      {"NaN in A", A_nan, B, Q, scalar(1), "A has a non-finite entry"},
      {"Inf in Q", A, B, Q_inf, scalar(1), "Q has a non-finite entry"},
      {"NaN in R", A, B, Q, scalar(nan), "R has a non-finite entry"},
      {"Q not symmetric", A, B, Q_asym, scalar(1), "Q is not symmetric"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const CareResult r = solve_care(c.A, c.B, c.Q, c.R);
    EXPECT_EQ(r.status, CareStatus::invalid_input);
    EXPECT_NE(r.message.find(c.expect), std::string::npos) << r.message;
    EXPECT_EQ(r.P.size(), 0);
    EXPECT_EQ(r.K.size(), 0);
  }
}

TEST(Care, SymmetricWithinRoundingIsAccepted) {
  const System s = random_stabilisable(5, 2, 9);
  MatrixXd Q = s.Q;
  Q(0, 3) *= 1.0 + 1e-14;  // an asymmetry at rounding level, as from C^T C in another order
  const CareResult r = solve_care(s.A, s.B, Q, s.R);
  EXPECT_EQ(r.status, CareStatus::ok) << r.message;
}

TEST(Care, ToStringNamesEveryStatus) {
  EXPECT_STREQ(to_string(CareStatus::ok), "ok");
  EXPECT_STREQ(to_string(CareStatus::not_stabilizable), "not_stabilizable");
  EXPECT_STREQ(to_string(CareStatus::ill_conditioned), "ill_conditioned");
  EXPECT_STREQ(to_string(CareStatus::invalid_input), "invalid_input");
}

// ---- independent tool: GNU Octave (control package, SLICOT SB02OD + Newton) -----------------

struct ReferenceCase {
  std::string name;
  System system;
  MatrixXd P, K;
  double octave_residual = 0.0;
};

// Reads tests/data/care_reference.txt (format at the top of that file).
std::vector<ReferenceCase> read_reference(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream text;
  std::string line;
  while (std::getline(in, line)) text << line.substr(0, line.find('#')) << '\n';
  std::vector<ReferenceCase> cases;
  std::string token;
  auto expect = [&](const std::string& want) {
    text >> token;
    if (token != want)
      throw std::runtime_error(path + ": expected '" + want + "', got '" + token + "'");
  };
  auto matrix = [&](const std::string& name, Eigen::Index rows, Eigen::Index cols) {
    expect(name);
    MatrixXd X(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) {
        text >> token;
        X(i, j) = std::stod(token);
      }
    return X;
  };
  while (text >> token) {
    if (token != "case") throw std::runtime_error(path + ": expected 'case', got '" + token + "'");
    ReferenceCase c;
    Eigen::Index n = 0, m = 0;
    text >> c.name >> n >> m;
    c.system.A = matrix("A", n, n);
    c.system.B = matrix("B", n, m);
    c.system.Q = matrix("Q", n, n);
    c.system.R = matrix("R", m, m);
    c.P = matrix("P", n, n);
    c.K = matrix("K", m, n);
    expect("relative_residual");
    text >> token;
    c.octave_residual = std::stod(token);
    expect("end");
    cases.push_back(std::move(c));
  }
  return cases;
}

// P and K against Octave's to 1e-8 relative, where both sides have relative
// residuals of 1e-15 .. 1e-17: 1e-8 then allows a CARE condition number up to ~1e7, which
// covers the nearly unstabilisable case (P ~ 1e8). Additionally, entry by entry relative to
// sqrt(P_ii P_jj) (>= |P_ij| for P >= 0), so that small entries of the widely scaled cases are
// checked too and not only the largest.
TEST(Care, AgreesWithOctaveReference) {
  const std::vector<ReferenceCase> cases =
      read_reference(test::source_dir() + "/tests/data/care_reference.txt");
  ASSERT_GE(cases.size(), 7u);
  for (const ReferenceCase& c : cases) {
    SCOPED_TRACE(c.name);
    const System& s = c.system;
    EXPECT_LT(residual_of(s, c.P), 1e-13) << "the reference itself";
    const CareResult r = solve_care(s.A, s.B, s.Q, s.R);
    expect_valid_solution(s, r, 1e-13);
    EXPECT_MATRIX_NEAR(r.P, c.P, 1e-8, 0.0);
    EXPECT_MATRIX_NEAR(r.K, c.K, 1e-8, 0.0);
    double worst = 0.0;
    for (Eigen::Index i = 0; i < s.A.rows(); ++i)
      for (Eigen::Index j = 0; j < s.A.rows(); ++j)
        worst = std::max(worst, std::abs(r.P(i, j) - c.P(i, j)) /
                                    std::sqrt(c.P(i, i) * c.P(j, j)));
    EXPECT_LT(worst, 1e-8) << "entrywise, relative to sqrt(P_ii P_jj)";
    std::cout << "[ info ] " << c.name << ": residual " << r.relative_residual << " (Schur "
              << r.schur_residual << ", Octave " << c.octave_residual << "), max entrywise "
              << "difference to Octave " << worst << ", cond(U11) " << r.condition_estimate
              << "\n";
  }
}

}  // namespace
}  // namespace buckle::control
