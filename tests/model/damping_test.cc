// Tests of engine/model/damping: the Rayleigh fit of the paper (D = alpha M + beta K_e fitted to
// zeta_1 = 1.5 %, zeta_2 = 0.45 %) examined mode by mode, its refusal, and the modal damping
// model: "check what a Rayleigh fit to (zeta1, zeta2) does to every mode before trusting it"
// (docs/ARCHITECTURE.md#numerical-facts-to-honour).
//
// Oracles: the closed-form fit; Sylvester's law of inertia for counting modes below the zero
// crossing (independent of the dense eigenvalues the engine uses); modal projections
// Phi^T D Phi; the paper model's numbers stated in the README (to the digits stated).

#include "engine/model/damping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"
#include "tests/model/model_test_cases.h"
#include "tests/support/matrix_compare.h"

namespace buckle::model {
namespace {

using test::kEps;
using test::paper_parameters;

constexpr double kTwoPi = 2 * std::numbers::pi;

PlaneModel paper_plane(Plane p = Plane::y) { return extract_plane(assemble_fe_model(paper_parameters()), p); }

TEST(Damping, RayleighClosedForm) {
  // zeta(omega) = alpha / (2 omega) + beta omega / 2 through (omega_1, zeta_1), (omega_2, zeta_2):
  // two linear equations; the fit must reproduce both ratios (a handful of roundings with mild
  // cancellation: 1e-13 relative).
  for (auto [w1, z1, w2, z2] : {std::tuple{1259.3, 0.015, 3502.6, 0.0045}, std::tuple{10.0, 0.01, 30.0, 0.02},
                                std::tuple{5.0, 0.05, 6.0, 0.05}}) {
    const RayleighFit f = fit_rayleigh(w1, z1, w2, z2);
    EXPECT_NEAR(f.ratio(w1), z1, 1e-13 * z1);
    EXPECT_NEAR(f.ratio(w2), z2, 1e-13 * z2);
  }
  // Equal ratios at nearby frequencies: alpha, beta > 0 (no sign change anywhere).
  const RayleighFit f = fit_rayleigh(5.0, 0.05, 6.0, 0.05);
  EXPECT_GT(f.alpha_per_s, 0);
  EXPECT_GT(f.beta_s, 0);
}

TEST(Damping, PaperRayleighFitGivesMostModesNegativeDamping) {
  const BeamColumnParameters p = paper_parameters();
  const PlaneModel plane = paper_plane();
  const RayleighCheck c = check_rayleigh(plane, p.damping);
  // Fitted modes from the sparse solver (an algorithm independent of the dense one inside
  // check_rayleigh; Lanczos 1e-12). The dense eigenvalues have absolute error ~eps omega_max^2,
  // i.e. kappa = eps (omega_max / omega_1)^2 = 3.3e-8 relative for mode 1 (modal_analysis_test);
  // alpha and beta amplify it by the cancellation in zeta_2 omega_2 - zeta_1 omega_1 (factor ~6):
  // tolerance 10 kappa for alpha, beta, kappa for omega.
  const PlaneModes low = plane_modes(plane, 2);
  const double w1 = low.omega_rad_per_s(0), w2 = low.omega_rad_per_s(1);
  const double z1 = p.damping.zeta_1, z2 = p.damping.zeta_2;
  const double beta = 2 * (z2 * w2 - z1 * w1) / (w2 * w2 - w1 * w1);
  const double alpha = 2 * w1 * w2 * (z1 * w2 - z2 * w1) / (w2 * w2 - w1 * w1);
  const double kappa = kEps * (c.omega_max / w1) * (c.omega_max / w1);
  EXPECT_NEAR(c.omega_1, w1, kappa * w1);
  EXPECT_NEAR(c.omega_2, w2, kappa * w2);
  EXPECT_NEAR(c.fit.alpha_per_s, alpha, 10 * kappa * alpha);
  EXPECT_NEAR(c.fit.beta_s, beta, 10 * kappa * std::abs(beta));
  // beta < 0 because zeta_1 omega_1 > zeta_2 omega_2 (1.5 % at 200 Hz vs 0.45 % at 557 Hz).
  EXPECT_LT(c.fit.beta_s, 0.0);
  EXPECT_GT(c.fit.alpha_per_s, 0.0);
  // The fitted modes get exactly zeta_1, zeta_2 (1e-12 relative: fit + ratio roundings).
  EXPECT_NEAR(c.fit.ratio(c.omega_1), z1, 1e-12 * z1);
  EXPECT_NEAR(c.fit.ratio(c.omega_2), z2, 1e-12 * z2);
  // Zero crossing omega_0 = sqrt(-alpha / beta).
  const double f0 = c.zero_crossing_rad_per_s / kTwoPi;
  EXPECT_NEAR(c.zero_crossing_rad_per_s, std::sqrt(-c.fit.alpha_per_s / c.fit.beta_s), 4 * kEps * c.zero_crossing_rad_per_s);
  EXPECT_NEAR(c.zero_crossing_rad_per_s, std::sqrt(-alpha / beta), 10 * kappa * c.zero_crossing_rad_per_s);
  EXPECT_NEAR(c.fit.ratio(c.zero_crossing_rad_per_s), 0.0, 1e-13 * z1);
  // Mode count below omega_0 by Sylvester's law of inertia: the number of negative eigenvalues
  // of K_e - omega_0^2 M is the number of modes with omega < omega_0 (dense LDLT-free check via
  // symmetric eigenvalues of the shifted matrix; the nearest mode, 1100.8 or 1830.5 Hz, is 15 %
  // away from omega_0, far beyond round-off).
  const Eigen::MatrixXd K(plane.K_e), M(plane.M);
  const Eigen::VectorXd shifted =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K - c.zero_crossing_rad_per_s * c.zero_crossing_rad_per_s * M)
          .eigenvalues();
  const int below = static_cast<int>((shifted.array() < 0).count());
  const int total = static_cast<int>(plane.M.rows());  // 2N modes per plane
  std::printf("Rayleigh: alpha = %.6f 1/s, beta = %.6e s, zero crossing %.3f Hz, %d of %d modes negative,"
              " first negative mode %d (%.1f Hz), lowest zeta %.4f at %.4e Hz\n",
              c.fit.alpha_per_s, c.fit.beta_s, f0, c.negative_modes, total, c.first_negative_mode,
              plane_modes(plane, 4).omega_rad_per_s(3) / kTwoPi, c.lowest_ratio, c.omega_at_lowest / kTwoPi);
  EXPECT_EQ(below, 3);
  EXPECT_EQ(c.negative_modes, total - below);
  EXPECT_EQ(c.first_negative_mode, below + 1);
  // The README's numbers for N = 35 (Modelling choices, damping; 70 modes per plane): alpha =
  // 38.7 1/s, beta = -5.86e-7 s, 67 negative, first = mode 4 at 1830 Hz, zero crossing at
  // 1294 Hz. Integers exactly; the others to half a unit of the last stated digit, but the mode-4
  // frequency, a regression pin to 5 digits: 1830.5 Hz, printed by `model_tests
  // --gtest_filter=Damping.PaperRayleighFitGivesMostModesNegativeDamping` at 7749719.
  EXPECT_NEAR(c.fit.alpha_per_s, 38.7, 0.05);
  EXPECT_NEAR(c.fit.beta_s, -5.86e-7, 0.005e-7);
  EXPECT_EQ(total, 70);
  EXPECT_EQ(c.negative_modes, 67);
  EXPECT_EQ(c.first_negative_mode, 4);
  EXPECT_NEAR(f0, 1294.0, 0.5);
  EXPECT_NEAR(plane_modes(plane, 4).omega_rad_per_s(3) / kTwoPi, 1830.5, 0.05);
  // With beta < 0 and alpha > 0, zeta(omega) decreases monotonically, so the lowest ratio is that
  // of the highest mode (Lanczos, 1e-10): zeta_min = zeta(omega_max), the README's -4.5 at
  // 2.4 MHz; the ratio as a regression pin to 3 digits (-4.4843 printed by the same test at
  // 7749719).
  const double top = highest_omega_rad_per_s(plane);
  EXPECT_NEAR(c.omega_max, top, 1e-9 * top);
  EXPECT_NEAR(c.omega_at_lowest, c.omega_max, 0.0);
  EXPECT_NEAR(c.lowest_ratio, c.fit.ratio(top), 1e-9 * std::abs(c.lowest_ratio));
  EXPECT_NEAR(c.omega_at_lowest / kTwoPi, 2.4e6, 0.05e6);
  EXPECT_NEAR(c.lowest_ratio, -4.48, 0.005);
  // The summary says so.
  EXPECT_NE(c.describe().find("67 modes negative damping"), std::string::npos) << c.describe();
  // Both planes give the same check (identical matrices).
  const RayleighCheck cz = check_rayleigh(paper_plane(Plane::z), p.damping);
  EXPECT_EQ(cz.negative_modes, c.negative_modes);
  EXPECT_NEAR(cz.fit.beta_s, c.fit.beta_s, 1e-12 * std::abs(c.fit.beta_s));
}

TEST(Damping, RayleighWithNegativeModesIsRefusedUnlessAllowed) {
  DampingParameters d;
  d.model = DampingModel::rayleigh;
  const PlaneModel plane = paper_plane();
  try {
    damping_matrix(plane, d);
    FAIL() << "a Rayleigh fit with negative modal damping must be refused";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "model.damping.model");
    EXPECT_EQ(e.value(), "rayleigh");
    EXPECT_NE(e.reason().find("negative"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("allow_negative"), std::string::npos) << e.what();
  }
  // allow_negative: D = alpha M + beta K_e exactly, and the modes diagonalise it with
  // diag(Phi^T D Phi)_j = 2 zeta(omega_j) omega_j, including the negative ones. Round-off of
  // the 70 x 70 projection: ~eps * |beta| omega_max^2 * 70 ~ 1e-6 absolute against entries up
  // to 1.4e8; tolerance 1e-12 relative to the largest entry.
  d.allow_negative = true;
  const Eigen::MatrixXd D = damping_matrix(plane, d);
  const RayleighCheck c = check_rayleigh(plane, d);
  EXPECT_MATRIX_NEAR(D, Eigen::MatrixXd(c.fit.alpha_per_s * Eigen::MatrixXd(plane.M) + c.fit.beta_s * Eigen::MatrixXd(plane.K_e)),
                     4 * kEps, 0.0);
  const PlaneModes modes = plane_modes_dense(plane);
  const Eigen::VectorXd& w = modes.omega_rad_per_s;
  Eigen::VectorXd expected(w.size());
  for (int j = 0; j < w.size(); ++j) expected(j) = 2 * c.fit.ratio(w(j)) * w(j);
  EXPECT_MATRIX_NEAR(Eigen::MatrixXd(modes.shapes.transpose() * D * modes.shapes),
                     Eigen::MatrixXd(expected.asDiagonal()), 1e-12, 0.0);
  // A fit without negative modes needs no permission: beta > 0 needs zeta_2 omega_2 > zeta_1
  // omega_1, alpha > 0 needs zeta_1 omega_2 > zeta_2 omega_1; 1 % and 2 % satisfy both
  // (omega_2 / omega_1 = 2.78). Then zeta >= sqrt(alpha beta) > 0 everywhere (AM-GM).
  DampingParameters ok;
  ok.model = DampingModel::rayleigh;
  ok.zeta_1 = 0.01;
  ok.zeta_2 = 0.02;
  const RayleighCheck cok = check_rayleigh(plane, ok);
  EXPECT_EQ(cok.negative_modes, 0);
  EXPECT_EQ(cok.first_negative_mode, 0);
  EXPECT_GT(cok.fit.beta_s, 0);
  EXPECT_GE(cok.lowest_ratio, std::sqrt(cok.fit.alpha_per_s * cok.fit.beta_s) * (1 - 1e-12));
  EXPECT_NO_THROW(damping_matrix(plane, ok));
}

TEST(Damping, ModalModelGivesEveryModeExactlyItsRatio) {
  // D = M Phi diag(2 zeta_j omega_j) Phi^T M with Phi^T M Phi = I, so Phi^T D Phi =
  // diag(2 zeta_j omega_j) with zeta = (zeta_1, zeta_2, zeta_higher, ...). The dense modes are
  // M-orthonormal to ~1e-13, and the largest entry is 2 * 0.0045 * omega_max = 1.4e5; 1e-11
  // relative to it (~1e-6 absolute) bounds the projection round-off; the low modes' ratios are
  // additionally checked individually to 1e-9 relative (their entries are ~40 and the
  // absolute error of the projection ~1e-6 would show as 1e-8 otherwise).
  DampingParameters d;  // modal is the default
  ASSERT_EQ(d.model, DampingModel::modal);
  d.zeta_higher = 0.02;  // distinct from zeta_2 so that a wrong assignment shows
  const PlaneModel plane = paper_plane();
  const Eigen::MatrixXd D = damping_matrix(plane, d);
  EXPECT_MATRIX_NEAR(D, Eigen::MatrixXd(D.transpose()), 0.0, 0.0);
  const PlaneModes modes = plane_modes_dense(plane);
  const Eigen::VectorXd& w = modes.omega_rad_per_s;
  Eigen::VectorXd zeta = Eigen::VectorXd::Constant(w.size(), d.zeta_higher);
  zeta(0) = d.zeta_1;
  zeta(1) = d.zeta_2;
  const Eigen::MatrixXd P = modes.shapes.transpose() * D * modes.shapes;
  EXPECT_MATRIX_NEAR(P, Eigen::MatrixXd((2 * zeta.cwiseProduct(w)).asDiagonal()), 1e-11, 0.0);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(P(j, j) / (2 * w(j)), zeta(j), 1e-9 * zeta(j)) << j;
  // damping_ratios() reports the same ratios (exactly: they are copies).
  const Eigen::VectorXd r = damping_ratios(d, RayleighFit{}, w);
  EXPECT_MATRIX_NEAR(r, zeta, 0.0, 0.0);
  // Positive semi-definite: every mode damped (no negative eigenvalue beyond round-off).
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D).eigenvalues();
  EXPECT_GE(ev.minCoeff(), -1e-12 * ev.maxCoeff());
}

TEST(Damping, RatiosOfTheRayleighModelFollowTheFit) {
  DampingParameters d;
  d.model = DampingModel::rayleigh;
  const RayleighFit fit{38.7, -5.86e-7};
  const Eigen::VectorXd w = Eigen::Vector3d(1259.3, 3502.6, 1.5e7);
  const Eigen::VectorXd r = damping_ratios(d, fit, w);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(r(j), fit.ratio(w(j)));
  EXPECT_LT(r(2), 0.0);
}

}  // namespace
}  // namespace buckle::model
