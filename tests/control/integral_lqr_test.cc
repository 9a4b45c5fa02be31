// Tests of the integral LQR (engine/control/integral_lqr.h, paper eq. 16-24) on the paper model:
// the augmentation of eq. (19), the weight matrices, plane decoupling of the gain, closed-loop
// stability at every design load (also beyond F_cr,reduced), integral action against a constant
// imperfection force, and the gains against an independent tool (GNU Octave, data file
// tests/data/paper_gains_reference.txt from tests/control/octave/paper_gains_reference.sh).

#include "engine/control/integral_lqr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "engine/control/gain_schedule.h"
#include "engine/control/plane_care.h"
#include "tests/control/control_test_support.h"
#include "tests/support/matrix_compare.h"
#include "tests/support/paths.h"

namespace buckle::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using test_support::paper_plant;
using test_support::unloaded_reduced;
using Vector12 = Eigen::Matrix<double, 12, 1>;

// ---- eq. (19) and the weights -------------------------------------------------------------

TEST(IntegralLqr, AugmentHasTheBlockStructureOfEq19) {
  const ReducedModel& r = unloaded_reduced();
  for (const double F : {0.0, 1750.0, 3500.0}) {
    SCOPED_TRACE("F = " + std::to_string(F));
    const AugmentedSystem s = augment(r, F);
    EXPECT_TRUE((s.A.topLeftCorner<8, 8>() == r.A(F)));           // A_m(F)
    EXPECT_TRUE((s.A.topRightCorner<8, 4>().isZero(0.0)));        // integrals feed nothing
    EXPECT_TRUE((s.A.block<4, 4>(8, 0) == Matrix4::Identity()));  // dx_i/dt = q_m (eq. 18)
    EXPECT_TRUE((s.A.block<4, 8>(8, 4).isZero(0.0)));
    EXPECT_TRUE((s.B.topRows<8>() == r.B()));  // B_m
    EXPECT_TRUE((s.B.bottomRows<4>().isZero(0.0)));
  }
}

// Each named weight lands at the index of the state it names (eq. 17 order, integral_lqr.h);
// distinct values make any permutation visible.
TEST(IntegralLqr, WeightMatricesPutEveryNamedWeightAtItsIndex) {
  StateWeights q;
  q.q1_y = 1, q.q1_z = 2, q.q2_y = 3, q.q2_z = 4;
  q.q1_dot_y = 5, q.q1_dot_z = 6, q.q2_dot_y = 7, q.q2_dot_z = 8;
  q.integral_q1_y = 9, q.integral_q1_z = 10, q.integral_q2_y = 11, q.integral_q2_z = 12;
  const Matrix12 Q = state_weight_matrix(q);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) EXPECT_EQ(Q(i, j), i == j ? i + 1.0 : 0.0) << i << "," << j;
  InputWeights r;
  r.r_1 = 0.5, r.r_2 = 2, r.r_3 = 3, r.r_4 = 4;
  const Matrix4 R = input_weight_matrix(r);
  const Eigen::Vector4d expected(0.5, 2, 3, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_EQ(R(i, j), i == j ? expected(i) : 0.0) << i << "," << j;
}

// design_lqr solves the CARE of eq. (24) on exactly these matrices, plane by plane
// (plane_care.h, whose tests compare it with the whole problem's solve_care): integral_lqr on
// the 12 augmented states, lqr on the leading 8 (eq. 14) with zero integral columns in K.
TEST(IntegralLqr, DesignSolvesTheCareOfTheAugmentedOrModalSystem) {
  const ReducedModel& r = unloaded_reduced();
  const double F = 2000.0;
  ControllerParameters p;
  const AugmentedSystem s = augment(r, F);
  const Matrix12 Q = state_weight_matrix(p.q);
  const Matrix4 R = input_weight_matrix(p.r);
  const LqrDesign d = design_lqr(r, F, p);
  ASSERT_TRUE(d.ok()) << d.care.message;
  EXPECT_EQ(d.design_load_N, F);
  const CareResult c = solve_care_by_plane(s.A, s.B, Q, R);
  ASSERT_EQ(c.status, CareStatus::ok);
  EXPECT_TRUE(MatrixXd(d.K) == c.K);  // same call, deterministic solver
  p.kind = ControllerKind::lqr;
  const LqrDesign l = design_lqr(r, F, p);
  ASSERT_TRUE(l.ok()) << l.care.message;
  EXPECT_EQ(l.care.P.rows(), 8);
  const CareResult c8 =
      solve_care_by_plane(s.A.topLeftCorner<8, 8>(), s.B.topRows<8>(), Q.topLeftCorner<8, 8>(), R);
  ASSERT_EQ(c8.status, CareStatus::ok);
  EXPECT_TRUE(MatrixXd(l.K.leftCols<8>()) == c8.K);
  EXPECT_TRUE((l.K.rightCols<4>().isZero(0.0)));
}

// ---- gains and closed loop ----------------------------------------------------------------

// With diagonal Q (and R) the design problem is two uncoupled plane problems, so every gain
// from a y state to a z force (and vice versa) is zero: exactly, since design_lqr solves the
// planes separately (plane_care.h). Also for unequal y and z weights and for kind = lqr. With
// equal weights the y and z gains agree to 1e-12 of the largest gain (symmetric model).
TEST(IntegralLqr, DiagonalWeightsGiveAPlaneDecoupledGain) {
  const ReducedModel& r = unloaded_reduced();
  ControllerParameters equal, unequal, lqr;
  unequal.q.q1_z = 3e11;
  unequal.q.integral_q1_z = 5e15;
  unequal.r.r_2 = 2.0;
  lqr.kind = ControllerKind::lqr;
  struct Case {
    const char* name;
    const ControllerParameters* p;
  };
  for (const Case c : {Case{"default", &equal}, Case{"unequal y/z weights", &unequal}, Case{"lqr", &lqr}}) {
    for (const double F : equal.schedule.design_loads_N) {
      SCOPED_TRACE(std::string(c.name) + ", F = " + std::to_string(F));
      const LqrDesign d = design_lqr(r, F, *c.p);
      ASSERT_TRUE(d.ok()) << d.care.message;
      const double largest = d.K.cwiseAbs().maxCoeff();
      double worst = 0.0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 12; ++j)
          if (test_support::plane_of_input(i) != test_support::plane_of_state(j)) {
            worst = std::max(worst, std::abs(d.K(i, j)));
          }
      EXPECT_EQ(worst, 0.0) << "largest gain " << largest;
      if (c.p == &equal) {
        for (int i = 0; i < 4; i += 2)
          for (int j = 0; j < 12; j += 2)
            EXPECT_NEAR(d.K(i, j), d.K(i + 1, j + 1), 1e-12 * largest) << i << "," << j;
      }
    }
  }
}

// Every design of the default schedule stabilises the reduced model: the solver's closed-loop
// poles and, independently, Eigen's eigenvalues of the balanced A(F) - B K all have Re < 0,
// including F = 3500 N > F_cr,reduced = 3291.5 N, where the open loop is unstable (checked, so
// that the test is not vacuous there).
TEST(IntegralLqr, ClosedLoopIsStableAtEveryDefaultDesignLoad) {
  const ReducedModel& r = unloaded_reduced();
  const ControllerParameters p;
  ASSERT_GT(p.schedule.design_loads_N.back(), r.F_cr_reduced_N);
  for (const double F : p.schedule.design_loads_N) {
    SCOPED_TRACE("F = " + std::to_string(F));
    const LqrDesign d = design_lqr(r, F, p);
    ASSERT_TRUE(d.ok()) << d.care.message;
    EXPECT_LT(d.care.relative_residual, 1e-12);
    ASSERT_EQ(d.care.closed_loop_poles.size(), 12);
    EXPECT_LT(test_support::max_real_part(d.care.closed_loop_poles), 0.0);
    const AugmentedSystem s = augment(r, F);
    const Eigen::VectorXcd poles = test_support::eigenvalues(s.A - s.B * d.K);
    EXPECT_LT(test_support::max_real_part(poles), 0.0);
    const double open = test_support::max_real_part(test_support::eigenvalues(r.A(F)));
    if (F > r.F_cr_reduced_N) {
      EXPECT_GT(open, 0.0) << "open loop beyond F_cr,reduced";
    }
    std::cout << "[ info ] F = " << F << " N: max Re(closed-loop pole) " << test_support::max_real_part(poles)
              << " 1/s (open loop " << open << "), CARE residual " << d.care.relative_residual << "\n";
  }
}

// ---- integral action ----------------------------------------------------------------------

// The imperfection force of paper §4.2 (F_imp = 2 N at 234 degrees, midspan) as a modal force
// Phi^T b_imp F_imp: it enters the rate equations like B_m u does (eq. 2 projected with Phi).
Vector12 imperfection_disturbance() {
  const DesignPlant& plant = *paper_plant();
  const ModalBasis basis = compute_modal_basis(plant, 0.0);
  const VectorXd f = plant.fe.imperfection_load(model::ImperfectionParameters{});
  Vector12 d = Vector12::Zero();
  d.segment<4>(4) = basis.Phi.transpose() * f;
  return d;
}

// Reduced continuous closed loop x' = (A - B K) x + d with the constant imperfection force d.
// Equilibrium x_ss = -(A - B K)^-1 d:
//   integral LQR: the integrator rows of eq. (18) read 0 = q_m, so q_m = 0 exactly and the
//     integral states carry the force: the control force u = -K x_ss cancels the modal
//     imperfection force, B~ u = -Phi^T b_imp F_imp. Computed by LU, q_m is rounding: 1e-12 of
//     the lqr deflection (observed ~1e-39), and the force balance to 1e-9 of |d| (LU of a
//     matrix with entries from 1 to 1e7, observed ~1e-16).
//   lqr (no integral): q_m stays nonzero, at least half the passive deflection
//     Phi^T b F_imp / omega_1^2 of the unloaded beam (the modest LQR gains barely stiffen it:
//     the paper's reason for the integral term, §3.2).
TEST(IntegralLqr, IntegralActionRemovesTheStaticDeflectionAndLqrDoesNot) {
  const ReducedModel& r = unloaded_reduced();
  const Vector12 d = imperfection_disturbance();
  const double passive = d.segment<4>(4).norm() / r.K_e(0, 0);
  ASSERT_GT(passive, 1e-7);
  ControllerParameters integral, lqr;
  lqr.kind = ControllerKind::lqr;
  for (const double F : {0.0, 1500.0, 3000.0, 3500.0}) {
    SCOPED_TRACE("F = " + std::to_string(F));
    const AugmentedSystem s = augment(r, F);
    const LqrDesign di = design_lqr(r, F, integral), dl = design_lqr(r, F, lqr);
    ASSERT_TRUE(di.ok() && dl.ok());
    const Matrix12 Ai = s.A - s.B * di.K;
    const Vector12 xi = Ai.partialPivLu().solve(-d);
    const Matrix8 Al = s.A.topLeftCorner<8, 8>() - s.B.topRows<8>() * dl.K.leftCols<8>();
    const Eigen::Matrix<double, 8, 1> xl = Al.partialPivLu().solve(-d.head<8>());
    const double q_lqr = xl.head<4>().norm();
    EXPECT_GT(q_lqr, 0.5 * passive);
    EXPECT_LE(xi.head<4>().norm(), 1e-12 * q_lqr);
    const Eigen::Vector4d u = -di.K * xi;
    EXPECT_LE((r.B_force * u + d.segment<4>(4)).norm(), 1e-9 * d.norm());
    EXPECT_GT(xi.tail<4>().norm(), 0.0);
    std::cout << "[ info ] F = " << F << " N: steady |q_m| integral LQR " << xi.head<4>().norm() << ", LQR "
              << q_lqr << " (passive, F = 0: " << passive << ")\n";
  }
}

// The same by simulating the reduced closed loop from rest with the force switched on at t = 0,
// with the exact discretisation x_{k+1} = e^{A_cl h} x_k + (integral_0^h e^{A_cl s} ds) d
// (one matrix exponential of the lifted [A_cl d; 0 0] h, h = 1 ms). After 60 s (17 time
// constants of the slowest closed-loop pole, -0.29 1/s at 3000 N) the integral LQR's q_m has
// decayed below 1e-5 of its transient peak (e^{-17.6} = 2e-8, plus the error of the
// propagated exponential), while the lqr loop sits at its nonzero equilibrium (1e-6 relative).
TEST(IntegralLqr, SimulatedReducedClosedLoopSettlesToZeroDeflection) {
  const ReducedModel& r = unloaded_reduced();
  const Vector12 d = imperfection_disturbance();
  const double F = 3000.0, h = 1e-3;
  const int steps = 60000;
  const AugmentedSystem s = augment(r, F);
  ControllerParameters integral, lqr;
  lqr.kind = ControllerKind::lqr;
  for (const ControllerParameters* p : {&integral, &lqr}) {
    const bool with_integral = p == &integral;
    SCOPED_TRACE(with_integral ? "integral_lqr" : "lqr");
    const LqrDesign design = design_lqr(r, F, *p);
    ASSERT_TRUE(design.ok());
    Eigen::Matrix<double, 13, 13> lifted = Eigen::Matrix<double, 13, 13>::Zero();
    lifted.topLeftCorner<12, 12>() = s.A - s.B * design.K;
    lifted.topRightCorner<12, 1>() = d;
    const Eigen::Matrix<double, 13, 13> E = (lifted * h).exp();
    const Matrix12 Phi = E.topLeftCorner<12, 12>();
    const Vector12 Gamma = E.topRightCorner<12, 1>();
    Vector12 x = Vector12::Zero();
    double peak = 0.0;
    for (int k = 0; k < steps; ++k) {
      x = Phi * x + Gamma;
      peak = std::max(peak, x.head<4>().norm());
    }
    ASSERT_GT(peak, 0.0);
    if (with_integral) {
      EXPECT_LT(x.head<4>().norm(), 1e-5 * peak);
    } else {
      // The lqr loop's equilibrium from its 8 modal states (its integrators are open, pure
      // integrals of q_m, and make the 12 x 12 matrix singular).
      const Matrix8 A8 = s.A.topLeftCorner<8, 8>() - s.B.topRows<8>() * design.K.leftCols<8>();
      const Eigen::Matrix<double, 8, 1> x_ss = A8.partialPivLu().solve(-d.head<8>());
      EXPECT_GT(x.head<4>().norm(), 0.5 * peak);
      EXPECT_LT((x.head<4>() - x_ss.head<4>()).norm(), 1e-6 * x_ss.head<4>().norm());
    }
    std::cout << "[ info ] " << (with_integral ? "integral LQR" : "LQR") << " at F = " << F
              << " N: |q_m| peak " << peak << ", after 60 s " << x.head<4>().norm() << "\n";
  }
}

// ---- independent tool: GNU Octave ---------------------------------------------------------

struct ReferencePoint {
  double load_N = 0;
  MatrixXd A, B, Q, R, P, K;
  double octave_residual = 0;
};

struct Reference {
  double F_cr_N = 0, F_cr_reduced_N = 0;
  std::vector<ReferencePoint> points;
};

// Reads tests/data/paper_gains_reference.txt (format at the top of that file).
Reference read_reference(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream text;
  std::string line;
  while (std::getline(in, line)) text << line.substr(0, line.find('#')) << '\n';
  std::string token;
  auto expect = [&](const std::string& want) {
    text >> token;
    if (token != want) throw std::runtime_error(path + ": expected '" + want + "', got '" + token + "'");
  };
  auto number = [&] {
    text >> token;
    return std::stod(token);
  };
  auto matrix = [&](const std::string& name, Eigen::Index rows, Eigen::Index cols) {
    expect(name);
    MatrixXd X(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) X(i, j) = number();
    return X;
  };
  Reference ref;
  expect("F_cr_N");
  ref.F_cr_N = number();
  expect("F_cr_reduced_N");
  ref.F_cr_reduced_N = number();
  expect("points");
  const int count = static_cast<int>(number());
  for (int k = 0; k < count; ++k) {
    expect("point");
    ReferencePoint p;
    p.load_N = number();
    const auto n = static_cast<Eigen::Index>(number()), m = static_cast<Eigen::Index>(number());
    p.A = matrix("A", n, n);
    p.B = matrix("B", n, m);
    p.Q = matrix("Q", n, n);
    p.R = matrix("R", m, m);
    p.P = matrix("P", n, n);
    p.K = matrix("K", m, n);
    expect("relative_residual");
    p.octave_residual = number();
    expect("end");
    ref.points.push_back(std::move(p));
  }
  if (text >> token) throw std::runtime_error(path + ": unexpected '" + token + "' after the last point");
  return ref;
}

// max over columns j of max_i |a_ij - b_ij| / max_i |b_ij|. Column-relative because a column is
// one state, whose unit is arbitrary: rescaling state j (x_j = s x'_j) scales column j of K and
// nothing else, and the CARE's solution transforms exactly that way, so this measure does not
// depend on the units (a global max would leave the rate gains, 7 orders below the integral
// gains, unchecked). Zero entries (cross-plane) are held to the same bound.
double column_relative_difference(const MatrixXd& a, const MatrixXd& b) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    const double scale = b.col(j).cwiseAbs().maxCoeff();
    worst = std::max(worst, (a.col(j) - b.col(j)).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

const char* const kRegenerate =
    " - the model, the reduction or the default weights changed? Regenerate the reference with "
    "tests/control/octave/paper_gains_reference.sh (see its header) and review the diff.";

// The gains of the default study (paper model, default weights and schedule), designed through
// design_point / GainSchedule as `buckle design` and the simulation do, against Octave's care()
// + Newton refinement on the matrices exported by `buckle design --json --matrices`.
//  * The stored A, B, Q, R must be this build's: Q, R exactly (the weights round-trip through
//    %.17g); A, B to 1e-10 of their largest entry (Octave's jsondecode reads the JSON with up to
//    1 ulp error, observed 1.4e-16 relative; the sparse eigensolver's noise, ~1e-12 of omega_2^2
//    in K~_e's off-diagonal, may differ between builds; anything larger is a model change and
//    the reference must be regenerated).
//  * K to 1e-8 column-relative (as in tests/numerics/care_test.cc; observed 1e-10 .. 1.2e-9, the largest at 3500 N,
//    with OpenBLAS or the reference BLAS alike: both solutions have residuals
//    of 1e-16, and the difference is the CARE's conditioning times rounding).
//  * P entrywise relative to sqrt(P_ii P_jj) (>= |P_ij| for P >= 0), 1e-8, as in tests/numerics/care_test.cc.
//  * Octave's own residual below 1e-13 (the reference is a solution).
TEST(PaperGains, AgreeWithTheOctaveReference) {
  const Reference ref = read_reference(test::source_dir() + "/tests/data/paper_gains_reference.txt");
  const ControllerParameters p;
  auto plant = paper_plant();
  GainSchedule schedule(plant, p);
  ASSERT_EQ(ref.points.size(), p.schedule.design_loads_N.size()) << kRegenerate;
  ASSERT_EQ(schedule.points().size(), ref.points.size());
  EXPECT_NEAR(ref.F_cr_N, plant->F_cr_N, 1e-12 * plant->F_cr_N) << kRegenerate;
  EXPECT_NEAR(ref.F_cr_reduced_N, schedule.points().front().reduced.F_cr_reduced_N,
              1e-12 * ref.F_cr_reduced_N)
      << kRegenerate;
  double worst_K = 0.0, worst_P = 0.0;
  for (size_t k = 0; k < ref.points.size(); ++k) {
    const ReferencePoint& c = ref.points[k];
    const SchedulePoint& mine = schedule.points()[k];
    SCOPED_TRACE("F = " + std::to_string(c.load_N) + " N");
    ASSERT_EQ(c.load_N, mine.load_N) << kRegenerate;
    const AugmentedSystem s = augment(mine.reduced, mine.load_N);
    ASSERT_EQ(c.A.rows(), 12);
    ASSERT_EQ(c.B.cols(), 4);
    EXPECT_TRUE(c.Q == MatrixXd(state_weight_matrix(p.q))) << kRegenerate;
    EXPECT_TRUE(c.R == MatrixXd(input_weight_matrix(p.r))) << kRegenerate;
    EXPECT_TRUE(buckle::test::matrices_near(MatrixXd(s.A), c.A, 1e-10)) << kRegenerate;
    EXPECT_TRUE(buckle::test::matrices_near(MatrixXd(s.B), c.B, 1e-10)) << kRegenerate;
    EXPECT_LT(c.octave_residual, 1e-13);
    const double dK = column_relative_difference(MatrixXd(mine.design.K), c.K);
    EXPECT_LT(dK, 1e-8);
    double dP = 0.0;
    const MatrixXd& P = mine.design.care.P;
    for (Eigen::Index i = 0; i < 12; ++i)
      for (Eigen::Index j = 0; j < 12; ++j)
        dP = std::max(dP, std::abs(P(i, j) - c.P(i, j)) / std::sqrt(c.P(i, i) * c.P(j, j)));
    EXPECT_LT(dP, 1e-8);
    worst_K = std::max(worst_K, dK);
    worst_P = std::max(worst_P, dP);
    std::cout << "[ info ] F = " << c.load_N << " N: K vs Octave " << dK << " (column-relative), P " << dP
              << "; residual buckle " << mine.design.care.relative_residual << ", Octave "
              << c.octave_residual << "\n";
  }
  std::cout << "[ info ] paper gains vs Octave over " << ref.points.size() << " loads: K " << worst_K
            << ", P " << worst_P << "\n";
}

}  // namespace
}  // namespace buckle::control
