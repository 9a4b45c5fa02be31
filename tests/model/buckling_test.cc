// Tests of engine/model/buckling: the ideal buckling loads (eq. 25), the static response of the
// imperfect beam-column and F_adm_static (paper §4.2).
//
// Oracles:
// - the paper (F_cr = 3206 N, F_x,0.5 = 2858 N = 0.89 F_cr);
// - an independent exact solution of the same continuous model (Euler-Bernoulli beam under
//   compression F between two unloaded extensions, lateral/rotational springs at the supports,
//   piezo stacks at the extension ends): EI v'''' + F v'' = 0 on the beam, EI_ext v'''' = 0 on
//   the extensions, 12 transfer conditions -> det D(F) = 0 (ExactColumn below);
// - closed forms: pi^2 EI / l^2 (pinned-pinned), the rotational-spring column (-> 4 pi^2 EI / l^2),
//   F l^3 / (48 EI) and its clamped counterpart; the cubic-Hermite dispersion relation;
// - residuals and Sylvester's law of inertia for the singularity of K_e - F_cr K_g.

#include "engine/model/buckling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "engine/numerics/sparse_eigen.h"
#include "tests/model/model_test_cases.h"
#include "tests/support/matrix_compare.h"

namespace buckle::model {
namespace {

using test::beam_EI;
using test::kEps;
using test::paper_parameters;

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Exact buckling loads of the continuous model of one plane (y: k_l_y, k_p_y, k_r_z).
//
// Unknowns (12): extension A  v = a0 + a1 xi + a2 xi^2 + a3 xi^3,  xi = (x + l_e) / l_e;
//                beam         v = c1 + c2 s + c3 cos(mu l s) + c4 sin(mu l s), s = x / l, mu^2 = F/EI;
//                extension B  v = b0 + b1 eta + ...,                eta = (x - l) / l_e.
// With m = EI v'' and q = EI v''' + F v' (F only on the beam; the extensions carry no axial
// force, as in the FE model), the stationarity of
//   U = 1/2 int EI v''^2 - 1/2 F int_beam v'^2 + 1/2 sum k (v or v')^2
// gives: free ends m = 0 and q = +-k_p v; at each support continuity of v, v' and the jumps
// m_ext - m_beam = -+k_r v', q_beam - q_ext = -+k_l v. Each row is scaled to unit max norm.
// Verified separately against a 40-digit mpmath evaluation of the same determinant (roots agree
// to 1e-16 relative).
class ExactColumn {
 public:
  explicit ExactColumn(const BeamColumnParameters& p)
      : EI_(beam_EI(p)),
        EIe_(p.extension_youngs_modulus_Pa * kPi * std::pow(p.extension_radius_m, 4) / 4),
        l_(p.beam_length_m),
        le_(p.extension_length_m),
        A_(p.support_A),
        B_(p.support_B) {}

  double determinant(double F) const {
    const double mu = std::sqrt(F / EI_);
    using Row = Eigen::Matrix<double, 1, 4>;
    auto ext = [&](double xi, int kind) -> Row {
      Row r;
      switch (kind) {
        case 0: r << 1, xi, xi * xi, xi * xi * xi; break;
        case 1: r << 0, 1 / le_, 2 * xi / le_, 3 * xi * xi / le_; break;
        case 2: r << 0, 0, 2 * EIe_ / (le_ * le_), 6 * xi * EIe_ / (le_ * le_); break;
        default: r << 0, 0, 0, 6 * EIe_ / (le_ * le_ * le_); break;
      }
      return r;
    };
    auto beam = [&](double s, int kind) -> Row {
      const double c = std::cos(mu * l_ * s), sn = std::sin(mu * l_ * s);
      Row r;
      switch (kind) {
        case 0: r << 1, s, c, sn; break;
        case 1: r << 0, 1 / l_, -mu * sn, mu * c; break;
        case 2: r << 0, 0, -EI_ * mu * mu * c, -EI_ * mu * mu * sn; break;
        default:
          r << 0, F / l_, (EI_ * mu * mu * mu - F * mu) * sn, (-EI_ * mu * mu * mu + F * mu) * c;
          break;
      }
      return r;
    };
    Eigen::Matrix<double, 12, 12> D = Eigen::Matrix<double, 12, 12>::Zero();
    D.block<1, 4>(0, 0) = ext(0, 2);
    D.block<1, 4>(1, 0) = ext(0, 3) + A_.k_p_y * ext(0, 0);
    D.block<1, 4>(2, 0) = ext(1, 0), D.block<1, 4>(2, 4) = -beam(0, 0);
    D.block<1, 4>(3, 0) = ext(1, 1), D.block<1, 4>(3, 4) = -beam(0, 1);
    D.block<1, 4>(4, 0) = ext(1, 2), D.block<1, 4>(4, 4) = -beam(0, 2) + A_.k_r_z * beam(0, 1);
    D.block<1, 4>(5, 0) = -ext(1, 3), D.block<1, 4>(5, 4) = beam(0, 3) + A_.k_l_y * beam(0, 0);
    D.block<1, 4>(6, 4) = beam(1, 0), D.block<1, 4>(6, 8) = -ext(0, 0);
    D.block<1, 4>(7, 4) = beam(1, 1), D.block<1, 4>(7, 8) = -ext(0, 1);
    D.block<1, 4>(8, 4) = beam(1, 2) + B_.k_r_z * beam(1, 1), D.block<1, 4>(8, 8) = -ext(0, 2);
    D.block<1, 4>(9, 4) = -beam(1, 3) + B_.k_l_y * beam(1, 0), D.block<1, 4>(9, 8) = ext(0, 3);
    D.block<1, 4>(10, 8) = ext(1, 2);
    D.block<1, 4>(11, 8) = -ext(1, 3) + B_.k_p_y * ext(1, 0);
    for (int i = 0; i < 12; ++i) D.row(i) /= D.row(i).cwiseAbs().maxCoeff();
    return D.fullPivLu().determinant();
  }

  // The first `count` roots of det D(F) above F_start, by a scan in steps of `step` (smaller
  // than any root spacing here) and bisection to machine precision.
  std::vector<double> roots(int count, double F_start = 100.0, double step = 10.0) const {
    std::vector<double> out;
    double lo = F_start, d_lo = determinant(lo);
    while (static_cast<int>(out.size()) < count) {
      const double hi = lo + step, d_hi = determinant(hi);
      if ((d_lo > 0) != (d_hi > 0)) {
        double a = lo, b = hi, da = d_lo;
        for (int it = 0; it < 200 && b - a > 4 * kEps * b; ++it) {
          const double m = 0.5 * (a + b), dm = determinant(m);
          if ((dm > 0) == (da > 0)) a = m, da = dm;
          else b = m;
        }
        out.push_back(0.5 * (a + b));
      }
      lo = hi, d_lo = d_hi;
    }
    return out;
  }

 private:
  double EI_, EIe_, l_, le_;
  SupportParameters A_, B_;
};

// Lowest distinct buckling loads of one plane.
Eigen::VectorXd plane_loads(const BeamColumnParameters& p, int count) {
  return plane_buckling_loads_N(extract_plane(assemble_fe_model(p), Plane::y), count);
}

// ---------------------------------------------------------------------------------------------

TEST(Buckling, PaperCriticalLoad) {
  // Paper §4.1: F_cr = 3206 N for N = 35. The paper prints 4 significant digits, so the value it
  // computed lies within +-0.5 N (0.016 %; the README states 0.1 %).
  const FeModel m = assemble_fe_model(paper_parameters(35));
  const double F_cr = critical_load_N(m);
  std::printf("F_cr(N = 35) = %.6f N (paper 3206 N)\n", F_cr);
  EXPECT_NEAR(F_cr, 3206.0, 0.5);
  // Regression pin of the README's 3206.2 N, to the digit stated (3206.212245 N printed here and
  // `buckle model --json` F_cr_N = 3206.2122449494 at 7749719).
  EXPECT_NEAR(F_cr, 3206.2, 0.05);
  // The continuous model's exact value rounds to the paper's number as well, and to the README's
  // 3206.208 N ("the exact continuous solution"; 3206.208153558 N printed here at 7749719).
  const double exact = ExactColumn(paper_parameters()).roots(1)[0];
  std::printf("F_cr(exact continuous model) = %.9f N\n", exact);
  EXPECT_NEAR(exact, 3206.0, 0.5);
  EXPECT_NEAR(exact, 3206.208, 0.0005);
}

TEST(Buckling, CriticalLoadConvergesMonotonicallyWithOrderFour) {
  // N = 11, 19, 35, 67, 131 halve the beam element size h = l_b / (N - 3) each time (the
  // extensions stay one element each), so the trial spaces are nested and the conforming
  // Rayleigh-Ritz approximation decreases monotonically towards the exact load from above.
  // Cubic Hermite elements for a 4th-order operator: eigenvalue error O(h^{2(p+1-m)}) = O(h^4)
  // (Strang & Fix 1973, Thm. 6.1), i.e. observed order log2(e_h / e_{h/2}) -> 4.
  // Band [3.8, 4.2]: the leading correction to the asymptotic constant is O(h^2) relative
  // (observed order 3.96 already for 8 -> 16 elements), and the round-off floor of the FE
  // eigenvalue (~1e-10 relative at N = 131-259, where the error is 5e-9) moves the finest order
  // by < 0.05.
  const std::vector<int> Ns = {11, 19, 35, 67, 131};
  const double exact = ExactColumn(paper_parameters()).roots(1)[0];
  std::vector<double> F, err;
  for (int N : Ns) {
    F.push_back(critical_load_N(assemble_fe_model(paper_parameters(N))));
    err.push_back((F.back() - exact) / exact);
  }
  std::printf("   N   F_cr [N]            rel. error   order(exact)  order(Richardson)\n");
  for (size_t i = 0; i < Ns.size(); ++i) {
    std::printf("%4d   %.9f   %.3e", Ns[i], F[i], err[i]);
    if (i > 0) std::printf("   %.3f", std::log2(err[i - 1] / err[i]));
    if (i > 1) std::printf("         %.3f", std::log2((F[i - 2] - F[i - 1]) / (F[i - 1] - F[i])));
    std::printf("\n");
  }
  for (size_t i = 0; i < Ns.size(); ++i) {
    EXPECT_GT(err[i], 0.0) << "N = " << Ns[i] << ": a conforming FE load lies above the exact one";
    if (i == 0) continue;
    EXPECT_LT(F[i], F[i - 1]) << "monotone in N";
    const double order = std::log2(err[i - 1] / err[i]);
    EXPECT_GE(order, 3.8) << "N = " << Ns[i - 1] << " -> " << Ns[i];
    EXPECT_LE(order, 4.2) << "N = " << Ns[i - 1] << " -> " << Ns[i];
    if (i > 1) {
      const double richardson = std::log2((F[i - 2] - F[i - 1]) / (F[i - 1] - F[i]));
      EXPECT_GE(richardson, 3.8);
      EXPECT_LE(richardson, 4.2);
    }
  }
  // Finest mesh against the exact load: the h^4 error extrapolated from N = 67 (8.0e-8 / 16 =
  // 5.0e-9), plus the round-off floor: below 1e-8.
  EXPECT_LT(err.back(), 1e-8);
}

TEST(Buckling, SecondBucklingLoadMatchesExactSolution) {
  // The antisymmetric mode (6622 N) is the one in which the support springs k_l and the piezo
  // stacks k_p work; at N = 131 its h^4 error is ~ 5.5e-6 (N = 35) / 4^4 = 2.2e-8; tolerance
  // 5e-8 relative.
  const double exact2 = ExactColumn(paper_parameters()).roots(2)[1];
  const Eigen::VectorXd loads = plane_loads(paper_parameters(131), 2);
  std::printf("2nd buckling load: FE(N = 131) %.6f N, exact %.6f N\n", loads(1), exact2);
  EXPECT_NEAR(loads(1), exact2, 5e-8 * exact2);
}

TEST(Buckling, PinnedPinnedEulerLoad) {
  // k_p = 0, k_r = 0, k_l = 1e11 N/m: the extensions hang free and the supports are pins.
  // Model error from finite k_l: none for the symmetric first mode (model_test_cases.h): its
  // support displacement is exactly zero, checked below by changing k_l by 100x.
  // Discretisation error: on a uniform mesh the pinned-pinned mode is a Bloch wave, and the
  // cubic Hermite element with consistent K_g gives F_h / F = 1 + (k h)^4 / 720 + O((k h)^6),
  // k = pi / l (derived from the 2 x 2 Bloch pencil; the 1/720 constant was confirmed to 6
  // digits at 40-digit precision). At 32 elements (k h)^4 / 720 = 1.29e-7; the O((k h)^6)
  // remainder is 0.15 % of it. We require the observed error to equal the predicted one within
  // 1 % (+ 1e-12 for round-off), which also makes this a test of the element matrices'
  // constants (observed: 1.2896e-7 vs 1.2902e-7).
  const BeamColumnParameters p = test::pinned_parameters(35, 1e11);
  const double EI = beam_EI(p), l = p.beam_length_m;
  const double F_euler = kPi * kPi * EI / (l * l);
  const double F = plane_loads(p, 1)(0);
  const double kh = kPi / 32.0;
  const double predicted = std::pow(kh, 4) / 720.0;
  const double observed = F / F_euler - 1.0;
  std::printf("pinned-pinned: F = %.9f N, pi^2 EI/l^2 = %.9f N, rel. error %.4e (predicted %.4e)\n", F,
              F_euler, observed, predicted);
  EXPECT_NEAR(observed, predicted, 0.01 * predicted + 1e-12);
  EXPECT_NEAR(F_euler, 940.0, 0.5);  // Table 1's beam: pi^2 EI / l^2 = 940 N to 3 digits
  // Independence of k_l (exact for the symmetric mode): k_l = 1e9 gives the same load to the
  // eigen solver's tolerance (Lanczos 1e-12, times 10 for the differently conditioned K_e).
  const double F_soft = plane_loads(test::pinned_parameters(35, 1e9), 1)(0);
  EXPECT_NEAR(F_soft, F, 1e-11 * F);
}

// Symmetric buckling load of a column on rotational end springs k_r (translation held):
// v = cos(mu (x - l/2)) - cos(mu l / 2) and EI v''(0) = k_r v'(0) give
//   tan(mu l / 2) = -EI mu / k_r,   mu l / 2 in (pi/2, pi),   F = EI mu^2,
// which tends to the clamped-clamped 4 pi^2 EI / l^2 as k_r -> inf with
//   F / F_cc = 1 - 4 EI / (k_r l) + O(k_r^-2).
double rotational_spring_column_load(double EI, double l, double k_r) {
  auto f = [&](double t) { return std::tan(t) + EI * (2 * t / l) / k_r; };  // t = mu l / 2
  double a = 0.5 * kPi + 1e-9, b = kPi;  // f(a) < 0 < f(b)
  for (int it = 0; it < 200 && b - a > 4 * kEps * b; ++it) {
    const double m = 0.5 * (a + b);
    (f(m) < 0 ? a : b) = m;
  }
  const double mu = (a + b) / l;
  return EI * mu * mu;
}

TEST(Buckling, ClampedClampedLoadFromRotationalSpringColumn) {
  // k_p = 0, k_l = 1e11 N/m (irrelevant for the symmetric mode), k_r = 1e9 N m/rad.
  // (1) FE against the exact load of the rotational-spring column: discretisation error of the
  //     clamped mode at N = 131 (~1e-8 by the h^4 scaling of N = 35 -> 67 -> 131 printed
  //     below); we check the observed order in the same band as the paper case and the N = 131
  //     error below 1e-8.
  // (2) Limit 4 pi^2 EI / l^2: the spring leaves 4 EI / (k_r l) = 1.5e-7 relative; tolerance
  //     that bound + the N = 131 discretisation bound (1e-8), with the sign (spring is softer).
  // Conditioning: k_r = 1e9 against the element rotation stiffness 4 EI / h ~ 2e4 (N = 131)
  // is a ratio 5e4; the penalty-like spring costs at most eps * 5e4 ~ 1e-11 of accuracy.
  const double k_r = 1e9;
  const BeamColumnParameters p0 = test::clamped_parameters(35, 1e11, k_r);
  const double EI = beam_EI(p0), l = p0.beam_length_m;
  const double exact = rotational_spring_column_load(EI, l, k_r);
  const double F_cc = 4 * kPi * kPi * EI / (l * l);
  std::vector<double> err;
  for (int N : {35, 67, 131}) {
    const double F = plane_loads(test::clamped_parameters(N, 1e11, k_r), 1)(0);
    err.push_back(F / exact - 1);
    std::printf("clamped: N = %3d  F = %.9f N  rel. error vs spring column %.3e\n", N, F, err.back());
  }
  std::printf("clamped: spring column %.9f N, 4 pi^2 EI/l^2 = %.9f N\n", exact, F_cc);
  for (size_t i = 1; i < err.size(); ++i) {
    EXPECT_GT(err[i], 0.0);
    const double order = std::log2(err[i - 1] / err[i]);
    EXPECT_GE(order, 3.8);
    EXPECT_LE(order, 4.2);
  }
  EXPECT_LT(err.back(), 1e-8);
  const double F131 = exact * (1 + err.back());
  const double spring_bound = 4 * EI / (k_r * l);
  EXPECT_LT(F131, F_cc * (1 + 1e-8));
  EXPECT_NEAR(F131, F_cc, (spring_bound + 1e-8) * F_cc);
  // The first-order spring correction itself: exact / F_cc - 1 = -4 EI / (k_r l) to O(k_r^-2)
  // (relative remainder ~ 4 EI / (k_r l) = 1.5e-7, i.e. 1 % is ample).
  EXPECT_NEAR(exact / F_cc - 1, -spring_bound, 0.01 * spring_bound);
}

TEST(Buckling, PlanesGiveIdenticalLoadsAndTheFullPencilAgrees) {
  // The round beam has no preferred direction: the full model lists every load twice. Both
  // planes' exact eigenvalues coincide (the z-plane matrices are the y-plane ones under
  // v -> w, phi_z -> -phi_y, fe_model_test), so the computed pair differs by at most twice the
  // Lanczos tolerance (1e-12 relative each): 2e-12.
  // Independently, the dense solver on the full 140-DOF pencil (z-plane assembly included)
  // gives the same pairs: dense error ~ eps * lambda_max / lambda_j; 1e-10 relative.
  const FeModel m = assemble_fe_model(paper_parameters());
  const Eigen::VectorXd loads = buckling_loads_N(m, 4);
  EXPECT_NEAR(loads(0), loads(1), 2e-12 * loads(0));
  EXPECT_NEAR(loads(2), loads(3), 2e-12 * loads(2));
  const GeneralizedEigenpairs dense =
      lowest_generalized_eigenpairs_dense(Eigen::MatrixXd(m.K_e), Eigen::MatrixXd(m.K_g), 4);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(dense.values(j), loads(j), 1e-10 * loads(j)) << j;
  EXPECT_EQ(critical_load_N(m), loads(0));
}

TEST(Buckling, ElasticMinusGeometricStiffnessIsSingularAtTheCriticalLoad) {
  const FeModel m = assemble_fe_model(paper_parameters());
  const PlaneModel plane = extract_plane(m, Plane::y);
  const GeneralizedEigenpairs e = lowest_generalized_eigenpairs(plane.K_e, plane.K_g, 2);
  const double F_cr = e.values(0), F_2 = e.values(1);
  const Eigen::MatrixXd Ke(m.K_e), Kg(m.K_g);
  const Eigen::MatrixXd Kp_e(plane.K_e), Kp_g(plane.K_g);
  // (1) Residual of the buckling mode: ||(K_e - F_cr K_g) x|| / (||K_e|| ||x||). Lanczos stops at
  // a relative eigenvalue accuracy of 1e-12, and the mode's residual is of that order relative
  // to ||F K_g x|| <= ||K_e x||; tolerance 1e-12.
  const Eigen::VectorXd x = e.vectors.col(0);
  const Eigen::VectorXd Kx = Kp_e * x, Gx = F_cr * Kp_g * x;
  const double residual = (Kx - Gx).norm() / (Kp_e.norm() * x.norm());
  const double relative = (Kx - Gx).norm() / Kx.norm();
  std::printf("buckling mode residual %.3e (scaled by ||K_e|| ||x||), %.3e (by ||K_e x||)\n", residual,
              relative);
  // Observed 2e-19 resp. 6e-12. The first form is the conventional scaling by the matrix norm; a
  // wrong load by dF changes it by only dF ||K_g x|| / (||K_e|| ||x||) ~ 1e-7 dF/F, so the second, scaled by ||K_e x|| (~ relative
  // eigenvalue error), is the sharp one: Lanczos stops at 1e-12 relative in the K inner product,
  // which in this 2-norm residual may grow by the conditioning between the norms: 1e-10.
  EXPECT_LT(residual, 1e-14);
  EXPECT_LT(relative, 1e-10);
  // (2) Smallest singular value of the full K_e - F K_g relative to the largest: tiny at F_cr,
  // and 4 orders of magnitude larger at 0.99 F_cr (so the check can fail).
  auto sigma_ratio = [&](double F) {
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(Ke - F * Kg).singularValues();
    return s(s.size() - 1) / s(0);
  };
  const double at = sigma_ratio(F_cr), below = sigma_ratio(0.99 * F_cr);
  std::printf("sigma_min/sigma_max: %.3e at F_cr, %.3e at 0.99 F_cr\n", at, below);
  EXPECT_LT(at, 1e-4 * below);
  // (3) Sylvester's law of inertia: the number of negative eigenvalues of K_e - F K_g equals
  // the number of buckling loads below F (K_e > 0). Full model, dense: 0 just below F_cr, 2 just
  // above (one per plane), 2 just below the second distinct load, 4 above. Relative offset
  // 1e-5: the eigenvalue crossing zero is then +-3.9e-4 (F_cr) resp. +-8.1e-4 (F_2), against the
  // dense solver's absolute round-off eps max|lambda| = 2.7e-6 (max|lambda| = 1.2e10): margin
  // > 100. The next buckling load is far away (6622 N), so no other eigenvalue crosses.
  auto negatives = [&](double F) {
    const Eigen::VectorXd l = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ke - F * Kg).eigenvalues();
    const Eigen::Index k = [&] { Eigen::Index i; l.cwiseAbs().minCoeff(&i); return i; }();
    std::printf("F = %.6f N: eigenvalue nearest 0 = %.3e, max |eigenvalue| = %.3e\n", F, l(k),
                l.cwiseAbs().maxCoeff());
    return static_cast<int>((l.array() < 0).count());
  };
  EXPECT_EQ(negatives(F_cr * (1 - 1e-5)), 0);
  EXPECT_EQ(negatives(F_cr * (1 + 1e-5)), 2);
  EXPECT_EQ(negatives(F_2 * (1 - 1e-5)), 2);
  EXPECT_EQ(negatives(F_2 * (1 + 1e-5)), 4);
}

// ---------------------------------------------------------------------------------------------
// Static response.

TEST(Buckling, PinnedPinnedMidspanDeflectionUnderCentralForce) {
  // Pins on lateral springs k_l (extensions free), unit force at midspan, F_x = 0. Cubic Hermite
  // elements are exact at the nodes for nodal loads (the exact deflection is piecewise cubic),
  // and each support spring carries F/2, so
  //   v(x) = F x (3 l^2 - 4 x^2) / (48 EI) + F / (2 k_l),  theta = F (l^2 - 4 x^2) / (16 EI)
  // for 0 <= x <= l/2 (mirror for the other half), and the free extensions continue the end
  // tangent straight. So only round-off remains: the solve is backward stable and this load
  // case excites the soft bending directions of K_e, not the stiff spring/extension ones
  // (observed 3e-12 of max|r|); tolerance 1e-9 relative, still 50x below the spring term
  // F / (2 k_l) that the expected shape includes (5.7e-8).
  const double k_l = 1e11, F = 1.0;
  const BeamColumnParameters p = test::pinned_parameters(35, k_l);
  const FeModel m = assemble_fe_model(p);
  const double EI = beam_EI(p), l = p.beam_length_m, le = p.extension_length_m;
  const Eigen::VectorXd r = static_response(m, 0.0, F * m.b_imp_y);
  auto v = [&](double x) {
    const double s = std::min(x, l - x);
    return F * s * (3 * l * l - 4 * s * s) / (48 * EI) + F / (2 * k_l);
  };
  auto theta = [&](double x) {
    const double s = std::min(x, l - x), sign = x <= l / 2 ? 1.0 : -1.0;
    return sign * F * (l * l - 4 * s * s) / (16 * EI);
  };
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(m.dofs);
  for (int k = 1; k <= m.nodes - 2; ++k) {
    expected(dof_index(k, Dof::v)) = v(m.node_x_m[k]);
    expected(dof_index(k, Dof::phi_z)) = theta(m.node_x_m[k]);
  }
  expected(dof_index(0, Dof::v)) = v(0) - le * theta(0);
  expected(dof_index(0, Dof::phi_z)) = theta(0);
  expected(dof_index(m.nodes - 1, Dof::v)) = v(l) + le * theta(l);
  expected(dof_index(m.nodes - 1, Dof::phi_z)) = theta(l);
  EXPECT_MATRIX_NEAR(r, expected, 1e-9, 0.0);
  std::printf("pinned static shape: max |r - exact| / max |exact| = %.3e\n",
              (r - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff());
  const double delta = r(dof_index(m.central_node, Dof::v));
  const double textbook = F * l * l * l / (48 * EI);
  std::printf("pinned midspan deflection %.12e m/N, F l^3/(48 EI) = %.12e m/N (rel %.3e)\n", delta,
              textbook, delta / textbook - 1);
  EXPECT_NEAR(delta, textbook + F / (2 * k_l), 1e-9 * textbook);
  // Limit k_l -> inf: the spring adds F/(2 k_l), i.e. 24 EI / (k_l l^3) = 5.7e-8 relative.
  EXPECT_NEAR(delta, textbook, (24 * EI / (k_l * l * l * l) + 1e-9) * textbook);
  // z plane: the same deflection along w (phi_y = -w').
  const Eigen::VectorXd rz = static_response(m, 0.0, F * m.b_imp_z);
  EXPECT_NEAR(rz(dof_index(m.central_node, Dof::w)), delta, 1e-12 * delta);
  EXPECT_NEAR(rz(dof_index(1, Dof::phi_y)), -theta(0), 1e-9 * theta(0));
}

TEST(Buckling, ClampedMidspanDeflectionUnderCentralForce) {
  // Rotational springs k_r at both supports: superposition of the simply supported beam
  // (F l^3 / 48 EI, end slope F l^2 / 16 EI) and equal end moments M (end slope M l / 2 EI,
  // midspan M l^2 / 8 EI); compatibility M = k_r (slope) gives
  //   M = (F l^2 / 16 EI) / (1/k_r + l / 2 EI),  delta = F l^3/48EI - M l^2/8EI + F/(2 k_l),
  // exact at the nodes (tolerance 1e-9 as in the pinned case), and delta -> F l^3 / (192 EI)
  // for k_r -> inf with relative error ~ 2 * 4 EI / (k_r l) (= 1.2e-6 for k_r = 1e8; bound
  // checked with the exact expression below).
  const double k_l = 1e11, k_r = 1e8, F = 1.0;
  const BeamColumnParameters p = test::clamped_parameters(35, k_l, k_r);
  const FeModel m = assemble_fe_model(p);
  const double EI = beam_EI(p), l = p.beam_length_m;
  const double M = (F * l * l / (16 * EI)) / (1 / k_r + l / (2 * EI));
  const double expected = F * l * l * l / (48 * EI) - M * l * l / (8 * EI) + F / (2 * k_l);
  const double delta = static_response(m, 0.0, F * m.b_imp_y)(dof_index(m.central_node, Dof::v));
  EXPECT_NEAR(delta, expected, 1e-9 * expected);
  const double clamped = F * l * l * l / (192 * EI);
  std::printf("clamped midspan deflection %.12e, F l^3/(192 EI) = %.12e (rel %.3e)\n", delta, clamped,
              delta / clamped - 1);
  EXPECT_NEAR(delta, clamped, std::abs(expected / clamped - 1) * clamped + 1e-9 * clamped);
  EXPECT_LT(std::abs(expected / clamped - 1), 8 * EI / (k_r * l));
}

TEST(Buckling, StaticResponseIsAnEquilibrium) {
  // Residual ||(K_e - F K_g) r - f|| / (||K_e - F K_g|| ||r||): backward-stable sparse LDLT,
  // ~ eps * growth; tolerance 1e-13 (observed ~1e-16).
  const FeModel m = assemble_fe_model(paper_parameters());
  const Eigen::VectorXd f = m.imperfection_load({2.0, 234.0});
  for (double F : {0.0, 2000.0, 3200.0}) {
    const Eigen::VectorXd r = static_response(m, F, f);
    const SparseMatrix K = m.K_e - F * m.K_g;
    const double res = (K * r - f).norm() / (Eigen::MatrixXd(K).norm() * r.norm());
    EXPECT_LT(res, 1e-13) << "F = " << F;
  }
}

TEST(Buckling, ImperfectionAngleOnlyRotatesTheDeflection) {
  // The symmetric beam-column responds to a lateral force in any direction with the same
  // deflection magnitude, in the direction of the force: |r_c| independent of theta_imp and
  // atan2(w_c, v_c) = theta_imp. Both planes have identical matrices, so the magnitude agrees
  // to round-off of cos^2 + sin^2 (4 eps) and the solve: 1e-12 relative; angle 1e-10 rad.
  const FeModel m = assemble_fe_model(paper_parameters());
  const double F = 2500.0;
  const double reference = midspan_deflection_m(m, static_response(m, F, m.imperfection_load({2.0, 0.0})));
  for (double angle : {30.0, 90.0, 137.0, 180.0, 234.0, 300.5}) {
    const Eigen::VectorXd r = static_response(m, F, m.imperfection_load({2.0, angle}));
    EXPECT_NEAR(midspan_deflection_m(m, r), reference, 1e-12 * reference) << angle;
    const double direction = std::atan2(r(dof_index(m.central_node, Dof::w)), r(dof_index(m.central_node, Dof::v)));
    const double wrapped = std::remainder(direction - angle * kPi / 180.0, 2 * kPi);
    EXPECT_NEAR(wrapped, 0.0, 1e-10) << angle;
  }
}

TEST(Buckling, AdmissibleStaticLoadOfThePaper) {
  // Paper §4.2: |r_c| = 0.5 mm is reached at F_x,0.5 = 2858 N = 0.89 F_cr (F_imp = 2 N at
  // 234 deg). The paper's number comes from a slow-ramp simulation, ours from the static
  // response, so it is not the same computation; the README states that the passive load
  // reproduces the paper to 0.1 % (static: 2859.8 N, +0.063 %). The ratio is printed with 2
  // digits in the paper: |F/F_cr - 0.89| <= 0.005.
  const FeModel m = assemble_fe_model(paper_parameters());
  const ImperfectionParameters imp{2.0, 234.0};
  const AdmissibleLoad a = admissible_static_load(m, imp);
  const double F_cr = critical_load_N(m);
  std::printf("F_adm_static = %.6f N = %.5f F_cr (paper 2858 N = 0.89 F_cr), %d bisections\n", a.F_N,
              a.F_N / F_cr, a.iterations);
  EXPECT_TRUE(a.reached);
  EXPECT_NEAR(a.F_N, 2858.0, 0.001 * 2858.0);
  EXPECT_NEAR(a.F_N / F_cr, 0.89, 0.005);
  // Regression pin of the README's "static: 2859.8 N", to the digit stated (2859.796004 N printed
  // here and `buckle model --json` F_adm_static_N = 2859.7960041802 at 7749719).
  EXPECT_NEAR(a.F_N, 2859.8, 0.05);
  // Residual: at F_adm the midspan deflection is the admissible one. Bisection stops at
  // |dF| <= 1e-9 F; the deflection's sensitivity d ln|r| / d ln F = F / (F_cr - F) ~ 8 turns that
  // into ~1e-8 relative: tolerance 1e-7.
  const double d = midspan_deflection_m(m, static_response(m, a.F_N, m.imperfection_load(imp)));
  EXPECT_NEAR(d, 0.5e-3, 1e-7 * 0.5e-3);
  // Independence of the angle (bisection tolerance 1e-9 each: 1e-8 relative).
  for (double angle : {0.0, 90.0, 315.0}) {
    const AdmissibleLoad b = admissible_static_load(m, {2.0, angle});
    EXPECT_NEAR(b.F_N, a.F_N, 1e-8 * a.F_N) << angle;
  }
}

TEST(Buckling, AdmissibleLoadWithoutImperfectionIsNeverReached) {
  const FeModel m = assemble_fe_model(paper_parameters());
  const AdmissibleLoad a = admissible_static_load(m, {0.0, 234.0});
  EXPECT_FALSE(a.reached);
  EXPECT_EQ(a.F_N, critical_load_N(m));
}

TEST(Buckling, AdmissibleLoadIsZeroWhenTheUnloadedDeflectionAlreadyExceedsIt) {
  // F_imp large enough that |r_c(F = 0)| > 0.5 mm: |r_c(0)| = F_imp * b^T K_e^-1 b is linear in
  // F_imp, so F_imp = 2 * 0.5 mm / |r_c(0, 1 N)| certainly exceeds it.
  const FeModel m = assemble_fe_model(paper_parameters());
  const double unit = midspan_deflection_m(m, static_response(m, 0.0, m.b_imp_y));
  const AdmissibleLoad a = admissible_static_load(m, {2 * 0.5e-3 / unit, 0.0});
  EXPECT_EQ(a.F_N, 0.0);
}

}  // namespace
}  // namespace buckle::model
