// Tests of engine/simulate/planar_plant: the continuous state space of one bending plane of the
// full FE truth model in scaled coordinates (physical state [r; dr/dt; a] = scale .* x: the
// velocities divided by omega_s, then a dgebal power-of-two balancing) and its exact
// zero-order-hold discretisation (Van Loan's block exponential).
//
// Oracles: an eigendecomposition of the continuous A, V exp(Lambda T) V^-1 and
// V diag((exp(lambda T) - 1) / lambda) V^-1 B (an algorithm independent of scaling and
// squaring); the semigroup property E(T1 + T2) = E(T2) E(T1) from separate expm calls; the
// unscaled (physical) state space assembled here from the plane matrices, and the modal closed
// form of the damped oscillators in physical coordinates; the spectral mapping
// rho(E) = exp(max Re(lambda) T); static equilibrium residuals; the closed form of the actuator lag.

#include "engine/simulate/planar_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/control/anti_aliasing_filter.h"
#include "engine/model/modal_analysis.h"
#include "tests/simulate/simulate_test_support.h"
#include "tests/numerics/zoh_reference.h"
#include "tests/support/matrix_compare.h"

namespace buckle::simulate {
namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using test_support::kEps;
using test_support::paper_model;
using test::expect_close;
using test::reference_EG;

constexpr double kT = 1e-4;  // the default controller sample period (10 kHz)

double relative_error(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

MatrixXd EG_of(const DiscretePlant& d) {
  MatrixXd EG(d.E.rows(), d.E.cols() + d.G.cols());
  EG << d.E, d.G;
  return EG;
}

// (exp(z) - 1) / z without cancellation: exp(x + iy) - 1 = (expm1(x) cos y - 2 sin^2(y / 2))
// + i exp(x) sin y.
std::complex<double> phi1(std::complex<double> z) {
  if (std::abs(z) < 1e-8) return 1.0 + 0.5 * z;
  const double x = z.real(), y = z.imag();
  const std::complex<double> em1(std::expm1(x) * std::cos(y) - 2.0 * std::pow(std::sin(0.5 * y), 2),
                                 std::exp(x) * std::sin(y));
  return em1 / z;
}

// [E G] over T by eigendecomposition of the continuous A (diagonalisable: modal damping gives
// every mode a distinct complex pair). `condition` receives the 2-norm condition number of V.
MatrixXd EG_by_eigendecomposition(const MatrixXd& A, const MatrixXd& B, double T, double& condition) {
  const Eigen::EigenSolver<MatrixXd> es(A, true);
  const MatrixXcd V = es.eigenvectors();
  const VectorXcd lambda = es.eigenvalues();
  const Eigen::PartialPivLU<MatrixXcd> lu(V);
  const Eigen::JacobiSVD<MatrixXcd> svd(V);
  condition = svd.singularValues()(0) / svd.singularValues().tail(1)(0);
  VectorXcd e(lambda.size()), g(lambda.size());
  for (Eigen::Index j = 0; j < lambda.size(); ++j) {
    e(j) = std::exp(lambda(j) * T);
    g(j) = T * phi1(lambda(j) * T);
  }
  const MatrixXcd E = V * e.asDiagonal() * lu.inverse();
  const MatrixXcd G = V * g.asDiagonal() * lu.solve(B.cast<std::complex<double>>());
  // The imaginary parts cancel between conjugate pairs to rounding; they are discarded.
  MatrixXd EG(A.rows(), A.cols() + B.cols());
  EG << E.real(), G.real();
  return EG;
}

// The plane's state space in physical (unscaled) coordinates [r; dr/dt], assembled here from
// the plane matrices without going through build_planar_plant.
struct UnscaledPlane {
  MatrixXd A0, A1, B;
};
UnscaledPlane unscaled(const model::StructuralModel& m, int p) {
  const model::PlaneModel& plane = m.planes[p];
  const int n = static_cast<int>(plane.M.rows());
  const MatrixXd Minv = MatrixXd(plane.M).inverse();
  UnscaledPlane u;
  u.A0 = MatrixXd::Zero(2 * n, 2 * n);
  u.A1 = MatrixXd::Zero(2 * n, 2 * n);
  u.A0.topRightCorner(n, n).setIdentity();
  u.A0.bottomLeftCorner(n, n) = -Minv * MatrixXd(plane.K_e);
  u.A0.bottomRightCorner(n, n) = -Minv * m.damping[p];
  u.A1.bottomLeftCorner(n, n) = Minv * MatrixXd(plane.K_g);
  u.B = MatrixXd::Zero(2 * n, 3);
  u.B.bottomRows(n) << Minv * plane.B, Minv * plane.b_imp;
  return u;
}

// ---------------------------------------------------------------------------------------------

TEST(PlanarPlant, CoordinatesAreAnExactDiagonalScalingOfThePhysicalOnes) {
  // planar_plant.h: physical state = scale .* x with scale = D (powers of two from dgebal) and
  // the velocity entries times omega_s, omega_s the highest natural frequency of the plane.
  // Checked against the physical state space assembled here from M, K_e, K_g, D, B, b_imp:
  //   A_scaled = S^-1 A_phys S,  B_scaled = S^-1 B_phys,  C_scaled = C_phys S,
  // to 1e-13 relative to the largest entry of each matrix (after scaling the entries are of
  // balanced size, so this is a sharp check; the powers of two are exact, omega_s and M^-1 add a
  // few roundings, M^-1 is formed by a different factorisation here; measured <= 7e-15).
  const model::StructuralModel& m = *paper_model();
  const PlanarPlant plant = build_planar_plant(m, model::Plane::y, 0.0);
  const int n = plant.dofs;
  ASSERT_EQ(plant.states, 2 * n);
  ASSERT_EQ(plant.scale.size(), 2 * n);
  // omega_s: the dense eigenvalues of the same pencil (an independent solver) give it to
  // ~eps kappa(M) relative; 1e-8 is far above that and far below any scaling mistake.
  const double omega_max = model::plane_modes_dense(m.planes[0]).omega_rad_per_s.maxCoeff();
  EXPECT_NEAR(plant.omega_scale, omega_max, 1e-8 * omega_max);
  for (int i = 0; i < 2 * n; ++i) {
    const double d = i < n ? plant.scale(i) : plant.scale(i) / plant.omega_scale;
    int exponent = 0;
    EXPECT_EQ(std::frexp(d, &exponent), 0.5) << "scale " << i << " = " << d << " is not a power of two";
  }
  const UnscaledPlane u = unscaled(m, 0);
  const Eigen::VectorXd& S = plant.scale;
  const double F = 2500.0;
  const Eigen::VectorXd Si = S.cwiseInverse();
  MatrixXd C_phys = MatrixXd::Zero(5, 2 * n);
  C_phys.leftCols(n).topRows(2) = m.planes[0].C;
  C_phys(2, m.planes[0].central_lateral) = 1.0;
  C_phys.leftCols(n).bottomRows(2) = m.planes[0].B.transpose();
  const double e_A0 = relative_error(plant.A0, Si.asDiagonal() * u.A0 * S.asDiagonal());
  const double e_A1 = relative_error(plant.A1, Si.asDiagonal() * u.A1 * S.asDiagonal());
  const double e_B = relative_error(plant.B, Si.asDiagonal() * u.B);
  const double e_C = relative_error(plant.C_out, C_phys * S.asDiagonal());
  std::printf("scaled vs physical: rel. error A0 %.1e, A1 %.1e, B %.1e, C %.1e\n", e_A0, e_A1, e_B, e_C);
  EXPECT_LT(e_A0, 1e-13);
  EXPECT_LT(e_A1, 1e-13);
  EXPECT_LT(e_B, 1e-13);
  EXPECT_EQ(e_C, 0.0) << "C only moves by powers of two";
  // What the scaling is for: ||A T||_1 drops from ~1e12 to ~3e3 (planar_plant.h), so scaling
  // and squaring needs ~10 squarings. Bound 1e4 (a factor 3 above the stated value).
  const double norm_scaled = (plant.system_matrix(F) * kT).cwiseAbs().colwise().sum().maxCoeff();
  const double norm_phys = ((u.A0 + F * u.A1) * kT).cwiseAbs().colwise().sum().maxCoeff();
  std::printf("omega_s = %.6e rad/s (%.1f kHz); ||A T||_1 physical %.2e, scaled %.2e\n", plant.omega_scale,
              plant.omega_scale / (2e3 * std::numbers::pi), norm_phys, norm_scaled);
  EXPECT_LT(norm_scaled, 1e4);
  EXPECT_GT(norm_phys, 1e10);
}

TEST(PlanarPlant, ExactDiscretisationMatchesEigendecomposition) {
  // The stiff paper model (N = 35, 140 states, omega_s T ~ 1500): [E G] from discretize_exact
  // (scaling and squaring on the Van Loan block matrix) against V exp(Lambda T) V^-1 and
  // V diag(T phi_1(lambda T)) V^-1 B. Error of the eigendecomposition route (first order):
  // eigenvalue errors of ~eps ||A|| kappa(V) move exp(lambda T) by T eps ||A|| kappa(V) (for the
  // modes that matter |exp(lambda T)| <= 1), and forming V D V^-1 adds ~eps kappa(V); so the
  // oracle is good to ~eps kappa(V) ||A T||_2, the tolerance (~2e-9; it is a worst-case bound,
  // the measured errors are ~1e-11). Loads below, near and above F_cr = 3206 N (the last is
  // unstable but just as well conditioned).
  const PlanarPlant plant = build_planar_plant(*paper_model(), model::Plane::y, 0.0);
  for (double F : {0.0, 2000.0, 3100.0, 3400.0}) {
    const MatrixXd A = plant.system_matrix(F);
    double kappa = 0;
    const MatrixXd reference = EG_by_eigendecomposition(A, plant.B, kT, kappa);
    const MatrixXd EG = EG_of(discretize_exact(plant, F, kT));
    const double norm_AT = (A * kT).operatorNorm();
    const double bound = kEps * kappa * norm_AT;
    const double err_E = relative_error(EG.leftCols(plant.states), reference.leftCols(plant.states));
    const double err_G = relative_error(EG.rightCols(3), reference.rightCols(3));
    std::printf("F = %6.0f N: kappa(V) = %.2e, ||A T|| = %.1f, bound %.1e; rel. error E %.2e, G %.2e\n", F,
                kappa, norm_AT, bound, err_E, err_G);
    EXPECT_LT(err_E, bound) << "F = " << F;
    EXPECT_LT(err_G, bound) << "F = " << F;
  }
}

TEST(PlanarPlant, ExactDiscretisationIsASemigroup) {
  // exp(A (T1 + T2)) = exp(A T2) exp(A T1) and G(T1 + T2) = E(T2) G(T1) + G(T2) (two ZOH steps
  // with the same held input), each map from its own expm call.
  // T1 = T2 = T/2 is bit-identical for scaling and squaring (A T/2 / 2^(s-1) = A T / 2^s
  // exactly, the last squaring is the product formed here), so E must agree exactly: a check
  // that nothing but expm enters E. The split T1 = 0.3 T, T2 = 0.7 T gives independent
  // roundings: expm's relative accuracy is ~eps times its condition number, >= ||A T||_1
  // ~3e3 here, i.e. ~1e-12; tolerance 1e-11.
  const PlanarPlant plant = build_planar_plant(*paper_model(), model::Plane::y, 0.0);
  for (double F : {0.0, 3000.0, 3400.0}) {
    const DiscretePlant half = discretize_exact(plant, F, kT / 2);
    const DiscretePlant full = discretize_exact(plant, F, kT);
    EXPECT_TRUE(MatrixXd(half.E * half.E) == full.E) << "F = " << F;
    const double err_half_G = relative_error(half.E * half.G + half.G, full.G);
    const DiscretePlant a = discretize_exact(plant, F, 0.3 * kT);
    const DiscretePlant b = discretize_exact(plant, F, 0.7 * kT);
    const double err_E = relative_error(b.E * a.E, full.E);
    const double err_G = relative_error(b.E * a.G + b.G, full.G);
    std::printf("F = %6.0f N: semigroup rel. error (T/2 + T/2) G %.2e; (0.3 T + 0.7 T) E %.2e, G %.2e\n", F,
                err_half_G, err_E, err_G);
    EXPECT_LT(err_half_G, 1e-11) << "F = " << F;
    EXPECT_LT(err_E, 1e-11) << "F = " << F;
    EXPECT_LT(err_G, 1e-11) << "F = " << F;
  }
}

TEST(PlanarPlant, ScaledDiscretisationEqualsThePhysicalOne) {
  // The discretisation in scaled coordinates mapped back, S E S^-1 and S G, must be the exact
  // ZOH map of the physical system. The direct check, expm of the unscaled physical A, is not
  // available at any N: the stiffest modes are the 7.5 mm steel extensions on their springs
  // (~2.4 MHz whatever the beam mesh), so ||A T||_1 ~ 1e12 even for N = 7, where the unscaled
  // expm returns NaN (printed below). Instead the physical map comes from the modal closed
  // form: with modal damping (D = M Phi diag(2 zeta omega) Phi^T M, classical) the modes q of
  // (K_e, M) at F = 0 decouple into damped oscillators q'' + 2 zeta omega q' + omega^2 q = f,
  //   exp over T: e^(-s T) [[c + s/w_d sn, sn/w_d], [-omega^2/w_d sn, c - s/w_d sn]],
  //   ZOH input: [(1 - e^(-s T)(c + s/w_d sn)) / omega^2; e^(-s T) sn / w_d],
  // s = zeta omega, w_d = omega sqrt(1 - zeta^2), c, sn = cos, sin(w_d T); r = Phi q, q = Phi^T M r.
  // zeta_j is read off Phi^T D Phi (whose off-diagonal part is checked to vanish). Accuracy of
  // the oracle: the dense modes are M-orthonormal to ~1e-13 (measured below), and the closed
  // form loses ~|log10(omega_1 T)| digits in 1 - cos for mode 1; compared in the scaled
  // coordinates relative to max|[E G]| like the other tests: tolerance 1e-9 (measured ~1e-12).
  const model::StructuralModel& m = *paper_model();
  const model::PlaneModel& pm = m.planes[0];
  const PlanarPlant plant = build_planar_plant(m, model::Plane::y, 0.0);
  const int n = plant.dofs;
  const model::PlaneModes modes = model::plane_modes_dense(pm);
  const MatrixXd& Phi = modes.shapes;
  const MatrixXd M(pm.M);
  const MatrixXd PtDP = Phi.transpose() * m.damping[0] * Phi;
  const double orthonormality = (Phi.transpose() * M * Phi - MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();
  const double off_diagonal = (PtDP - MatrixXd(PtDP.diagonal().asDiagonal())).cwiseAbs().maxCoeff() /
                              PtDP.diagonal().cwiseAbs().maxCoeff();
  std::printf("Phi^T M Phi - I: %.1e; off-diagonal of Phi^T D Phi: %.1e relative\n", orthonormality, off_diagonal);
  ASSERT_LT(orthonormality, 1e-10);
  ASSERT_LT(off_diagonal, 1e-10);
  MatrixXd P = MatrixXd::Zero(2 * n, 2 * n), Pu = MatrixXd::Zero(2 * n, 1);  // modal [q; q'] maps
  for (int j = 0; j < n; ++j) {
    const double w = modes.omega_rad_per_s(j), zeta = PtDP(j, j) / (2 * w);
    const double s = zeta * w, wd = w * std::sqrt(1 - zeta * zeta), e = std::exp(-s * kT);
    const double c = std::cos(wd * kT), sn = std::sin(wd * kT);
    P(j, j) = e * (c + s / wd * sn);
    P(j, n + j) = e * sn / wd;
    P(n + j, j) = -e * w * w / wd * sn;
    P(n + j, n + j) = e * (c - s / wd * sn);
    Pu(j, 0) = (1 - e * (c + s / wd * sn)) / (w * w);
    Pu(n + j, 0) = e * sn / wd;
  }
  MatrixXd to_physical = MatrixXd::Zero(2 * n, 2 * n), to_modal = MatrixXd::Zero(2 * n, 2 * n);
  to_physical.topLeftCorner(n, n) = Phi;
  to_physical.bottomRightCorner(n, n) = Phi;
  to_modal.topLeftCorner(n, n) = Phi.transpose() * M;
  to_modal.bottomRightCorner(n, n) = Phi.transpose() * M;
  const MatrixXd E_phys = to_physical * P * to_modal;
  MatrixXd forces(n, 3);  // modal forces of (u_A, u_B, f_imp)
  forces << Phi.transpose() * pm.B, Phi.transpose() * pm.b_imp;
  MatrixXd G_modal = MatrixXd::Zero(2 * n, 3);
  for (int k = 0; k < 3; ++k) {
    G_modal.col(k).head(n) = Pu.col(0).head(n).cwiseProduct(forces.col(k));
    G_modal.col(k).tail(n) = Pu.col(0).tail(n).cwiseProduct(forces.col(k));
  }
  const MatrixXd G_phys = to_physical * G_modal;
  const Eigen::VectorXd& S = plant.scale;
  MatrixXd reference(2 * n, 2 * n + 3);
  reference << S.cwiseInverse().asDiagonal() * E_phys * S.asDiagonal(), S.cwiseInverse().asDiagonal() * G_phys;
  const MatrixXd EG = EG_of(discretize_exact(plant, 0.0, kT));
  const double err_E = relative_error(EG.leftCols(2 * n), reference.leftCols(2 * n));
  const double err_G = relative_error(EG.rightCols(3), reference.rightCols(3));
  std::printf("scaled expm vs physical modal closed form: rel. error E %.2e, G %.2e\n", err_E, err_G);
  EXPECT_LT(err_E, 1e-9);
  EXPECT_LT(err_G, 1e-9);
  // For the record: the unscaled expm of the smallest model (not asserted: it is Eigen's
  // behaviour on an ill-posed input, not buckle's).
  const auto small = test_support::small_model(7);
  const UnscaledPlane u7 = unscaled(*small, 0);
  const MatrixXd e7 = (u7.A0 * kT).exp();
  std::printf("N = 7: unscaled ||A T||_1 = %.2e, expm finite: %s\n",
              (u7.A0 * kT).cwiseAbs().colwise().sum().maxCoeff(), e7.allFinite() ? "yes" : "no");
}

TEST(PlanarPlant, SpectralRadiusIsExpOfSpectralAbscissa) {
  // Spectral mapping: the eigenvalues of E = exp(A T) are exp(lambda T), so
  // rho(E) = exp(alpha T) with alpha = max Re(lambda(A)). rho(E) from Eigen's eigenvalue solver
  // on buckle's E; alpha from the same solver in long double (64-bit mantissa) on A, an
  // independent and ~2000x more precise computation. Tolerance 1e-9 absolute, against
  // 1 - rho = 1.6e-3 at F = 0 (the slowest decay is mode 2's, zeta_2 omega_2 = 15.8 1/s, below
  // mode 1's 18.9 1/s) and 8.8e-4 at F_cr - 0.5 N (mode 1 nearly static, decaying at
  // ~k_1(F) / (2 zeta_1 omega_1)). Away from F_cr both double computations agree with it to
  // ~1e-13; within 0.5 N of F_cr, where mode 1's stiffness k_1(F) is a 1:6400 cancellation,
  // they do not: measured (AMD EPYC, OpenBLAS) rho(E) off by 3.2e-10, almost all of it E's own
  // error (the long-double eigenvalues of the double E are off by as much), and exp(alpha T)
  // from double eigenvalues of A off by 9.8e-10, too close to the tolerance to assert.
  using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const PlanarPlant plant = build_planar_plant(*paper_model(), model::Plane::y, 0.0);
  const double F_cr = paper_model()->F_cr_N;
  for (double F : {0.0, 2000.0, F_cr - 0.5, F_cr + 0.5, 3300.0}) {
    const DiscretePlant d = discretize_exact(plant, F, kT);
    const double rho = Eigen::EigenSolver<MatrixXd>(d.E, false).eigenvalues().cwiseAbs().maxCoeff();
    const MatrixXld A = plant.system_matrix(F).cast<long double>();
    const long double alpha = Eigen::EigenSolver<MatrixXld>(A, false).eigenvalues().real().maxCoeff();
    const double mapped = static_cast<double>(std::exp(alpha * static_cast<long double>(kT)));
    std::printf("F = %6.0f N: rho(E) = %.12f, exp(alpha T) = %.12f (alpha = %.4Lf 1/s)\n", F, rho,
                mapped, alpha);
    EXPECT_NEAR(rho, mapped, 1e-9) << "F = " << F;
    if (F < F_cr) {
      EXPECT_LT(rho, 1.0) << "the passive plant below F_cr is stable";
    } else {
      EXPECT_GT(rho, 1.0) << "the passive plant above F_cr diverges";
    }
  }
  // At F = 0 the slowest decay among the modes (modal damping gives mode j exactly
  // zeta_j omega_j: Table 1 zeta_1 = 1.5 %, zeta_2 = zeta_higher = 0.45 %) is mode 2's
  // 0.45 % x omega_2; the dense modes give omega_2 independently of the state space. The real
  // part of a lightly damped pair is computed to ~eps |lambda| kappa ~1e-8 relative to
  // zeta omega; tolerance 1e-6 relative.
  const Eigen::VectorXd omega = model::plane_modes_dense(paper_model()->planes[0]).omega_rad_per_s;
  double slowest = INFINITY;
  for (int j = 0; j < omega.size(); ++j) slowest = std::min(slowest, (j == 0 ? 0.015 : 0.0045) * omega(j));
  EXPECT_DOUBLE_EQ(slowest, 0.0045 * omega(1));
  const double alpha = Eigen::EigenSolver<MatrixXd>(plant.system_matrix(0), false).eigenvalues().real().maxCoeff();
  EXPECT_NEAR(alpha, -slowest, 1e-6 * slowest);
}

TEST(PlanarPlant, StaticStateIsEquilibriumAndFixedPoint) {
  // static_state(F, f) solves (K_e - F K_g) r = b_imp f with zero velocity: residual at
  // rounding (CHOLMOD LDL^T, condition of K ~1e8: 1e-10 relative to |b f| is generous). The
  // same state must be a fixed point of the exact discrete map with the input (0, 0, f) held:
  // E x + G w = x, to the accuracy of E and G (~1e-12 relative, see above) amplified by the
  // ratio of max|x| to the entries that cancel: tolerance 1e-9 relative to max|x| (measured
  // ~1e-12). This is what lets the ramp start at rest.
  const PlanarPlant plant = build_planar_plant(*paper_model(), model::Plane::z, 0.0);
  const double f = 2.0;
  for (double F : {0.0, 2500.0, 3100.0}) {
    const Eigen::VectorXd x = plant.static_state(F, f);
    const Eigen::VectorXd r = plant.scale.head(plant.dofs).cwiseProduct(x.head(plant.dofs));  // physical
    EXPECT_TRUE(x.tail(plant.dofs).isZero(0.0));
    const Eigen::VectorXd residual = (plant.K_e - F * plant.K_g) * r - plant.b_imp * f;
    EXPECT_LT(residual.norm(), 1e-10 * (plant.b_imp * f).norm()) << "F = " << F;
    const DiscretePlant d = discretize_exact(plant, F, kT);
    const Eigen::VectorXd next = d.E * x + d.G * Eigen::Vector3d(0, 0, f);
    const double err = (next - x).cwiseAbs().maxCoeff() / x.cwiseAbs().maxCoeff();
    std::printf("F = %6.0f N: |r_c| = %.4f um, fixed-point rel. error %.2e\n", F,
                1e6 * std::abs(r(plant.central_lateral)), err);
    EXPECT_LT(err, 1e-9) << "F = " << F;
  }
  EXPECT_TRUE(plant.static_state(1000.0, 0.0).isZero(0.0));
}

TEST(PlanarPlant, ActuatorLagStatesHaveTheFirstOrderClosedForm) {
  // With f_a > 0 the two lag states obey da/dt = omega_a (u - a), independent of the structure:
  // in physical units their block of E is exp(-omega_a T) I, of G (columns u_A, u_B)
  // (1 - exp(-omega_a T)) I, and the imperfection column does not reach them. A scalar
  // exponential computed inside a 142 x 142 expm: its error is expm's, ~eps ||A T||_1 ~1e-12
  // on these O(1) entries; tolerance 1e-11 absolute.
  const double f_a = 2000.0;
  const PlanarPlant plant = build_planar_plant(*paper_model(), model::Plane::y, f_a);
  const int n = plant.dofs;
  ASSERT_EQ(plant.states, 2 * n + 2);
  const DiscretePlant d = discretize_exact(plant, 1500.0, kT);
  const Eigen::VectorXd& S = plant.scale;
  const MatrixXd E_phys = S.asDiagonal() * d.E * S.cwiseInverse().asDiagonal();
  const MatrixXd G_phys = S.asDiagonal() * d.G;
  const double decay = std::exp(-2 * std::numbers::pi * f_a * kT);
  EXPECT_MATRIX_NEAR(MatrixXd(E_phys.bottomRightCorner(2, 2)), MatrixXd(decay * Eigen::Matrix2d::Identity()), 0.0, 1e-11);
  EXPECT_MATRIX_NEAR(MatrixXd(d.E.bottomLeftCorner(2, 2 * n)), MatrixXd::Zero(2, 2 * n), 0.0, 1e-11)
      << "the structure does not act on the stacks";
  EXPECT_MATRIX_NEAR(MatrixXd(G_phys.bottomRows(2)),
                     MatrixXd((MatrixXd(2, 3) << 1 - decay, 0, 0, 0, 1 - decay, 0).finished()), 0.0, 1e-11);
  // The structure is driven only through the lag: no direct feedthrough of u into the
  // structural states in the continuous B.
  EXPECT_TRUE(plant.B.topLeftCorner(2 * n, 2).isZero(0.0));
}

TEST(PlanarPlant, ZeroOrderHoldMatchesTheLongDoubleExponential) {
  // The truth plane of Table 1 (140 states, ||A T||_1 = 3153, spectral radius 1532, so
  // s = 9): 70 kinematic rows take the row-copy path. Its exponential is ill-conditioned
  // enough that Eigen's double expm is itself off by 3e-12 to 7e-12 here; tolerance 2e-11.
  const PlanarPlant plant = build_planar_plant(*paper_model(), model::Plane::y, 0.0);
  for (double F : {0.0, 2500.0, 3300.0, 5000.0}) {
    const MatrixXd A = plant.system_matrix(F);
    const ZeroOrderHold z = zero_order_hold(A, plant.B, kT);
    char what[64];
    std::snprintf(what, sizeof what, "paper plant at %.0f N", F);
    expect_close(z, reference_EG(A, plant.B, kT), 2e-11, what);
  }
}

TEST(PlanarPlant, ZeroOrderHoldWithActuatorLagMatchesTheLongDoubleExponential) {
  // With f_a > 0 the two lag rows (da/dt = omega_a (u - a)) are single-entry rows too, and B
  // acts through them.
  const PlanarPlant plant = build_planar_plant(*paper_model(), model::Plane::z, 2000.0);
  const MatrixXd A = plant.system_matrix(3000.0);
  expect_close(zero_order_hold(A, plant.B, kT), reference_EG(A, plant.B, kT), 2e-11, "paper plant with lag");
}

}  // namespace
}  // namespace buckle::simulate

namespace buckle::simulate {
namespace {

// The anti-aliasing filter (unit DC gain) holds the strain at rest: the static state of the
// filtered plant reads the same gauge strains as the unfiltered one, its filter states are a
// true equilibrium (A x0 + B w = 0 with w = (0, 0, f_imp)), and the filtered plant's strain
// response to a support force at 4 kHz is the unfiltered one times the Butterworth H(j omega).
TEST(PlanarPlant, AntiAliasingFilterHoldsTheStrainAtRestAndFiltersAbove) {
  const model::StructuralModel& m = *test_support::paper_model();
  const PlanarPlant plain = build_planar_plant(m, model::Plane::y, 0.0);
  const PlanarPlant filtered = build_planar_plant(m, model::Plane::y, 0.0, 3, 2500.0);
  ASSERT_EQ(filtered.states, plain.states + 6);
  const double F = 2000.0;
  const Eigen::VectorXd x_plain = plain.static_state(F, 1.5), x_filtered = filtered.static_state(F, 1.5);
  const Eigen::Vector3d y_plain = plain.C_out.topRows(3) * x_plain, y_filtered = filtered.C_out.topRows(3) * x_filtered;
  EXPECT_LE((y_plain - y_filtered).cwiseAbs().maxCoeff(), 1e-12 * y_plain.cwiseAbs().maxCoeff());
  const Eigen::VectorXd rate = filtered.system_matrix(F) * x_filtered + filtered.B.col(2) * 1.5;
  EXPECT_LE(rate.cwiseAbs().maxCoeff(), 1e-9 * (filtered.system_matrix(F).cwiseAbs() * x_filtered.cwiseAbs()).maxCoeff());
  auto response = [&](const PlanarPlant& p, double f) {
    const std::complex<double> s(0.0, 2 * std::numbers::pi * f);
    const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(p.states, p.states) - p.system_matrix(F).cast<std::complex<double>>();
    return (p.C_out.row(0).cast<std::complex<double>>() * M.partialPivLu().solve(p.B.col(0).cast<std::complex<double>>()))(0, 0);
  };
  const std::complex<double> H = control::continuous_frequency_response(control::butterworth_lowpass(3, 2500.0), 4000.0);
  const std::complex<double> ratio = response(filtered, 4000.0) / response(plain, 4000.0);
  EXPECT_LE(std::abs(ratio - H), 1e-9 * std::abs(H));
}

// With a computation delay the sampled plant appends two delayed commands per buffer, zero at
// rest, with outputs zero on them.
TEST(PlanarPlant, DelayedSampledPlantAppendsTheCommands) {
  PlanarPlant p = build_planar_plant(*test_support::paper_model(), model::Plane::y, 0.0);
  p.delay_samples = 1.5;
  EXPECT_EQ(p.discrete_states(), p.states + 4);
  const DiscretePlant d = discretize_exact(p, 1000.0, 1e-4);
  EXPECT_EQ(d.E.rows(), p.states + 4);
  EXPECT_EQ(d.G.cols(), 3);
  const Eigen::VectorXd x0 = p.discrete_static_state(1000.0, 2.0);
  EXPECT_TRUE(x0.tail(4).isZero(0.0));
  EXPECT_TRUE(p.discrete_outputs().rightCols(4).isZero(0.0));
}

}  // namespace
}  // namespace buckle::simulate
