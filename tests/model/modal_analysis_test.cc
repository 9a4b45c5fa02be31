// Tests of engine/model/modal_analysis: natural frequencies and mass-normalised mode shapes of
// the unloaded and the axially loaded beam-column.
//
// Oracles: the pinned-pinned closed form omega_n = (n pi / l)^2 sqrt(EI / (rho A)) with the
// cubic-Hermite dispersion error and the support-spring correction derived below; orthogonality
// relations; the Hellmann-Feynman derivative d(omega^2)/dF = -phi^T K_g phi; the dense solver.

#include "engine/model/modal_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "engine/model/buckling.h"
#include "tests/model/model_test_cases.h"
#include "tests/support/matrix_compare.h"

namespace buckle::model {
namespace {

using test::beam_EI;
using test::beam_rho_A;
using test::kEps;
using test::paper_parameters;

constexpr double kPi = std::numbers::pi;

TEST(ModalAnalysis, PinnedPinnedNaturalFrequencies) {
  // Pins: k_p = 0, k_r = 0, k_l = 1e13 N/m, and extensions of negligible density (1e-6 kg/m^3,
  // mass 1e-12 of the beam's) so that the free extensions add neither stiffness nor inertia.
  // Expected relative error of omega_n at N = 35 (h = l/32), two effects:
  // (a) discretisation: the pinned mode is a Bloch wave on the uniform mesh, and cubic Hermite
  //     elements with consistent mass give omega_h^2 / omega^2 = 1 + (k h)^4 / 720 + O((k h)^6),
  //     k = n pi / l (2 x 2 Bloch pencil, constant confirmed at 40 digits), i.e. +(k h)^4 / 1440
  //     in omega; the O((k h)^6) remainder is <= 0.5 % of it for n <= 3;
  // (b) support flexibility: the pin reactions R = EI (n pi/l)^3 a move the springs by R / k_l;
  //     by Rayleigh's quotient omega^2 drops by the spring energy fraction 4 n^2 pi^2 EI / (k_l l^3)
  //     (= 9.4e-10 n^2 for k_l = 1e13), i.e. -2 n^2 pi^2 EI / (k_l l^3) in omega.
  // k_l = 1e13 keeps (b) at 0.7 % of (a) for n = 1 while K_e stays well conditioned (ratio to
  // the element stiffness 12 EI / h^3 ~ 1e5, costing ~eps * 1e5 = 2e-11 relative).
  // Tolerance: 1 % of (a) plus 10 % of (b) plus 1e-11.
  BeamColumnParameters p = test::pinned_parameters(35, 1e13);
  p.extension_density_kg_per_m3 = 1e-6;
  const PlaneModel plane = extract_plane(assemble_fe_model(p), Plane::y);
  const PlaneModes modes = plane_modes(plane, 3);
  const double EI = beam_EI(p), rhoA = beam_rho_A(p), l = p.beam_length_m, k_l = 1e13;
  for (int n = 1; n <= 3; ++n) {
    const double k = n * kPi / l;
    const double exact = k * k * std::sqrt(EI / rhoA);
    const double discretisation = std::pow(k * l / 32, 4) / 1440;
    const double spring = -2 * n * n * kPi * kPi * EI / (k_l * l * l * l);
    const double observed = modes.omega_rad_per_s(n - 1) / exact - 1;
    std::printf("pinned mode %d: f = %.6f Hz, exact %.6f Hz, rel. error %.4e (predicted %.4e + %.2e)\n", n,
                modes.omega_rad_per_s(n - 1) / (2 * kPi), exact / (2 * kPi), observed, discretisation, spring);
    EXPECT_NEAR(observed, discretisation + spring, 0.01 * discretisation + 0.1 * std::abs(spring) + 1e-11)
        << "mode " << n;
  }
}

TEST(ModalAnalysis, ModesAreMassNormalisedAndStiffnessOrthogonal) {
  // Phi^T M Phi = I and Phi^T K Phi = diag(omega^2) for the sparse modes of the paper model,
  // unloaded and at F = 2000 N (K = K_e - F K_g). Lanczos 1e-12 plus round-off of the products:
  // 1e-10 relative to the largest entry (omega_6^2 for K).
  const PlaneModel plane = extract_plane(assemble_fe_model(paper_parameters()), Plane::y);
  for (double F : {0.0, 2000.0}) {
    const PlaneModes modes = plane_modes(plane, 6, F);
    const Eigen::MatrixXd Phi = modes.shapes;
    const Eigen::MatrixXd M(plane.M), K = Eigen::MatrixXd(plane.K_e) - F * Eigen::MatrixXd(plane.K_g);
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(Phi.transpose() * M * Phi), Eigen::MatrixXd::Identity(6, 6), 1e-10, 0.0);
    const Eigen::VectorXd w2 = modes.omega_rad_per_s.cwiseAbs2();
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(Phi.transpose() * K * Phi), Eigen::MatrixXd(w2.asDiagonal()), 1e-10, 0.0);
    for (int j = 1; j < 6; ++j) EXPECT_GT(modes.omega_rad_per_s(j), modes.omega_rad_per_s(j - 1));
  }
}

TEST(ModalAnalysis, LoadedFrequencyDerivativeIsMinusModalGeometricStiffness) {
  // Hellmann-Feynman for K(F) phi = omega^2 M phi with phi^T M phi = 1:
  //   d(omega_j^2)/dF = -phi_j^T K_g phi_j.
  // Central difference with dF = 1 N at F = 2000 N: truncation ~ (dF)^2 omega''' / 6, relative
  // ~ (dF / (F_cr - F))^2 ~ 1e-6; Lanczos noise 1e-12 omega^2 / dF ~ 1e-9 relative: 1e-5.
  const PlaneModel plane = extract_plane(assemble_fe_model(paper_parameters()), Plane::y);
  const double F = 2000.0, dF = 1.0;
  const PlaneModes at = plane_modes(plane, 3, F), up = plane_modes(plane, 3, F + dF), down = plane_modes(plane, 3, F - dF);
  const Eigen::MatrixXd G(plane.K_g);
  for (int j = 0; j < 3; ++j) {
    const double fd = (std::pow(up.omega_rad_per_s(j), 2) - std::pow(down.omega_rad_per_s(j), 2)) / (2 * dF);
    const Eigen::VectorXd phi = at.shapes.col(j);
    const double hf = -phi.dot(G * phi);
    EXPECT_NEAR(fd, hf, 1e-5 * std::abs(hf)) << "mode " << j + 1;
  }
}

TEST(ModalAnalysis, FirstFrequencyVanishesAtTheCriticalLoad) {
  // omega_1^2(F) is positive below F_cr and K_e - F K_g stops being positive definite above it
  // (Sylvester): plane_modes must refuse F = 1.001 F_cr and give a first frequency that falls to
  // (almost) zero as F -> F_cr. Close to F_cr, omega_1^2 ~ c (F_cr - F) with c = -d(omega^2)/dF;
  // at F = (1 - 1e-4) F_cr that is ~1e-4 of omega_1^2(0) (within a factor of 3: the modal
  // derivative varies between F = 0 and F_cr).
  const FeModel m = assemble_fe_model(paper_parameters());
  const PlaneModel plane = extract_plane(m, Plane::y);
  const double F_cr = critical_load_N(m);
  EXPECT_THROW(plane_modes(plane, 1, 1.001 * F_cr), std::runtime_error);
  const double w0 = plane_modes(plane, 1, 0.0).omega_rad_per_s(0);
  const double w = plane_modes(plane, 1, (1 - 1e-4) * F_cr).omega_rad_per_s(0);
  const double ratio = (w * w) / (w0 * w0) / 1e-4;
  EXPECT_GT(ratio, 1.0 / 3);
  EXPECT_LT(ratio, 3.0);
}

TEST(ModalAnalysis, NaturalFrequenciesOfBothPlanesArePairedAndMatchPlaneModes) {
  // natural_frequencies_Hz merges both planes: every frequency twice, equal to twice the Lanczos
  // tolerance (2e-12 relative); they equal the plane modes / 2 pi (same computation: 1e-15).
  // Paper model, for the record: 200.42, 557.46, 1100.81 Hz.
  const FeModel m = assemble_fe_model(paper_parameters());
  const Eigen::VectorXd f = natural_frequencies_Hz(m, 6);
  const PlaneModes modes = plane_modes(extract_plane(m, Plane::z), 3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(f(2 * j), f(2 * j + 1), 2e-12 * f(2 * j));
    EXPECT_NEAR(f(2 * j), modes.omega_rad_per_s(j) / (2 * kPi), 2e-12 * f(2 * j));
  }
  std::printf("paper model: f_1..3 = %.4f, %.4f, %.4f Hz\n", f(0), f(2), f(4));
  // Regression pin to 5 digits: 200.4228 Hz printed here, `buckle model --json`
  // natural_frequencies_Hz[0] = 200.42281594107297 at 7749719.
  EXPECT_NEAR(f(0), 200.42, 0.005);
}

TEST(ModalAnalysis, SparseAndDenseModesAgree) {
  // Dense (all 2N modes: Eigen's generalized self-adjoint solver on L^-1 K L^-T, M = L L^T)
  // against sparse shift-invert Lanczos for the lowest 4, unloaded and at F = 3000 N.
  // The dense solver's eigenvalue error is absolute, ~eps omega_max^2, so its low modes are only
  // accurate to eps (omega_max / omega_j)^2 relative in omega^2 (3e-8 for mode 1 unloaded,
  // 5e-7 at 3000 N where omega_1 = 324 rad/s); Lanczos on the inverse is accurate to 1e-12.
  // Tolerance: that bound (halved for omega, doubled for safety) per mode. Shapes: sin(angle)
  // <= eigenvalue error / relative gap (gaps > 50 %), so 4x the eigenvalue bound, compared up
  // to sign: the "largest entry positive" rule ties for this symmetric structure (symmetric
  // and antisymmetric modes have mirror-image rotations of equal magnitude), so the two solvers
  // may legitimately pick opposite signs. Highest frequency: Lanczos at 1e-10 -> 1e-9.
  const PlaneModel plane = extract_plane(assemble_fe_model(paper_parameters()), Plane::y);
  for (double F : {0.0, 3000.0}) {
    const PlaneModes s = plane_modes(plane, 4, F), d = plane_modes_dense(plane, F);
    ASSERT_EQ(d.omega_rad_per_s.size(), 70);
    const double w_max = d.omega_rad_per_s(69);
    for (int j = 0; j < 4; ++j) {
      const double wj = d.omega_rad_per_s(j);
      const double bound = kEps * (w_max / wj) * (w_max / wj);
      EXPECT_NEAR(s.omega_rad_per_s(j), wj, bound * wj) << "F = " << F << ", mode " << j + 1;
      const Eigen::VectorXd a = s.shapes.col(j), b = d.shapes.col(j);
      const double angle = std::min((a - b).norm(), (a + b).norm()) / b.norm();
      EXPECT_LT(angle, 4 * bound + 1e-10) << "F = " << F << ", mode " << j + 1;
    }
    const Eigen::MatrixXd M(plane.M);
    EXPECT_MATRIX_NEAR(Eigen::MatrixXd(d.shapes.transpose() * M * d.shapes), Eigen::MatrixXd::Identity(70, 70),
                       1e-9, 0.0);
  }
  const double top = plane_modes_dense(plane).omega_rad_per_s(69);
  EXPECT_NEAR(highest_omega_rad_per_s(plane), top, 1e-9 * top);
  std::printf("highest mode of a plane: %.6e Hz\n", top / (2 * kPi));
}

}  // namespace
}  // namespace buckle::model
