// Tests of engine/model/beam_element: the Euler-Bernoulli element matrices (paper eq. 1 and the
// textbook M_el, K_e,el), their embedding into the 8-DOF order of eq. (3) with the sign
// convention phi_z = dv/dx, phi_y = -dw/dx, and the shape-function curvatures used by C_0.
//
// Oracles: the paper's K_g,el written out verbatim; Galerkin integrals of Hermite polynomials
// defined here independently (Gauss-Legendre quadrature, exact for the polynomial degrees
// involved); rigid-body and constant-curvature closed forms; finite differences.

#include "engine/model/beam_element.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "tests/model/model_test_cases.h"
#include "tests/support/matrix_compare.h"

namespace buckle::model {
namespace {

using test::kEps;

// Element lengths used throughout: the paper's beam element (0.4 m / 32) and a length far from
// 1 so that entries in l, l^2 and l^3 cannot be confused.
constexpr double kPaperElement = 0.4 / 32.0;
constexpr double kLongElement = 0.3;

// ---- independent Hermite cubic shape functions on s in [0, l] ----
// N1 = 1 - 3 xi^2 + 2 xi^3, N2 = l (xi - 2 xi^2 + xi^3), N3 = 3 xi^2 - 2 xi^3,
// N4 = l (-xi^2 + xi^3), xi = s / l; planar DOF order (u_a, theta_a, u_b, theta_b).
RowVector4 hermite(double l, double s) {
  const double x = s / l;
  RowVector4 n;
  n << 1 - 3 * x * x + 2 * x * x * x, l * (x - 2 * x * x + x * x * x), 3 * x * x - 2 * x * x * x,
      l * (-x * x + x * x * x);
  return n;
}
RowVector4 hermite_d1(double l, double s) {
  const double x = s / l;
  RowVector4 n;
  n << (-6 * x + 6 * x * x) / l, 1 - 4 * x + 3 * x * x, (6 * x - 6 * x * x) / l, -2 * x + 3 * x * x;
  return n;
}
RowVector4 hermite_d2(double l, double s) {
  const double x = s / l;
  RowVector4 n;
  n << (-6 + 12 * x) / (l * l), (-4 + 6 * x) / l, (6 - 12 * x) / (l * l), (-2 + 6 * x) / l;
  return n;
}

// 4-point Gauss-Legendre on [0, l]: exact for polynomials of degree <= 7; N^T N has degree 6,
// N'^T N' degree 4, N''^T N'' degree 2, so the Galerkin integrals below are exact up to
// round-off.
template <class Integrand>
Matrix4 gauss4(double l, Integrand f) {
  constexpr std::array<double, 4> x = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                       0.8611363115940526};
  constexpr std::array<double, 4> w = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                       0.3478548451374538};
  Matrix4 sum = Matrix4::Zero();
  for (int i = 0; i < 4; ++i) sum += w[i] * f(0.5 * l * (1 + x[i]));
  return 0.5 * l * sum;
}

// DOF scaling T = diag(1, 1/l, 1, 1/l) makes every entry of T A T of the same order, so that
// one relative tolerance (of the largest entry) is meaningful for the l^2 entries too.
Matrix4 scaled(const Matrix4& A, double l) {
  const Eigen::Vector4d t(1, 1 / l, 1, 1 / l);
  return t.asDiagonal() * A * t.asDiagonal();
}

TEST(CircularSection, AreaSecondMomentAndBendingStiffness) {
  // Table 1 beam: r = 4 mm, E = 75.8 GPa. Closed forms A = pi r^2, I = pi r^4 / 4; a few
  // roundings each, so 4 eps relative.
  const CircularSection s{75.8e9, 2789.0, 4.0e-3};
  const double pi = std::numbers::pi;
  EXPECT_NEAR(s.area_m2(), pi * 16e-6, 4 * kEps * pi * 16e-6);
  EXPECT_NEAR(s.second_moment_m4(), pi * 256e-12 / 4, 4 * kEps * pi * 64e-12);
  EXPECT_NEAR(s.bending_stiffness_N_m2(), 75.8e9 * pi * 64e-12, 8 * kEps * 15.3);
  // E I = 15.24 N m^2 to the 4 digits a hand calculation gives.
  EXPECT_NEAR(s.bending_stiffness_N_m2(), 15.24, 0.005);
}

TEST(BeamElement, GeometricStiffnessMatchesPaperEquation1Verbatim) {
  for (double l : {kPaperElement, kLongElement}) {
    // Eq. (1), upper triangle as printed, 1-based (row, col) -> value * l_el; times 1 / l_el.
    Matrix8 P = Matrix8::Zero();
    auto set = [&](int r, int c, double v) { P(r - 1, c - 1) = P(c - 1, r - 1) = v / l; };
    const double a = 6.0 / 5.0, b = l / 10.0, c = 2.0 / 15.0 * l * l, d = l * l / 30.0;
    set(1, 1, a), set(1, 4, b), set(1, 5, -a), set(1, 8, b);
    set(2, 2, a), set(2, 3, -b), set(2, 6, -a), set(2, 7, -b);
    set(3, 3, c), set(3, 6, b), set(3, 7, -d);
    set(4, 4, c), set(4, 5, -b), set(4, 8, -d);
    set(5, 5, a), set(5, 8, -b);
    set(6, 6, a), set(6, 7, b);
    set(7, 7, c);
    set(8, 8, c);
    // Every other entry of the printed matrix is 0 (e.g. (1,2), (1,3), (3,4), (7,8)). Both
    // sides compute the same fractions with at most two roundings each: 4 eps relative to the
    // largest entry (6/5 / l).
    EXPECT_MATRIX_NEAR(element_geometric_stiffness(l), P, 4 * kEps, 0.0);
    // The couplings whose sign differs between the planes (v-phi_z positive, w-phi_y negative),
    // exactly.
    const Matrix8 G = element_geometric_stiffness(l);
    EXPECT_GT(G(0, 3), 0.0);  // K_g,el(1,4) = +l/10 (y plane, v-phi_z)
    EXPECT_LT(G(1, 2), 0.0);  // K_g,el(2,3) = -l/10 (z plane, w-phi_y)
    EXPECT_NEAR(G(0, 3), 0.1, 4 * kEps);
    EXPECT_NEAR(G(1, 2), -0.1, 4 * kEps);
  }
}

TEST(BeamElement, PlanarMatricesEqualGalerkinIntegralsOfHermitePolynomials) {
  // M_el = m int N^T N, K_e,el = EI int N''^T N'', K_g,el = int N'^T N' (Petyt 2010, ch. 3),
  // evaluated with the independent polynomials above. Quadrature is exact; round-off of the
  // 4-point sum and of the quadrature nodes (16 digits) stays below 1e-14 of the largest scaled
  // entry.
  const double m = 0.14, EI = 15.24;
  for (double l : {kPaperElement, kLongElement}) {
    const Matrix4 M = gauss4(l, [&](double s) -> Matrix4 {
      const RowVector4 n = hermite(l, s);
      return m * n.transpose() * n;
    });
    const Matrix4 K = gauss4(l, [&](double s) -> Matrix4 {
      const RowVector4 n = hermite_d2(l, s);
      return EI * n.transpose() * n;
    });
    const Matrix4 G = gauss4(l, [&](double s) -> Matrix4 {
      const RowVector4 n = hermite_d1(l, s);
      return n.transpose() * n;
    });
    EXPECT_MATRIX_NEAR(scaled(planar_mass(l, m), l), scaled(M, l), 1e-14, 0.0);
    EXPECT_MATRIX_NEAR(scaled(planar_elastic_stiffness(l, EI), l), scaled(K, l), 1e-14, 0.0);
    EXPECT_MATRIX_NEAR(scaled(planar_geometric_stiffness(l), l), scaled(G, l), 1e-14, 0.0);
  }
}

TEST(BeamElement, EmbeddingPutsPlanesOnTheirDofsWithTheZPlaneRotationSignFlipped) {
  // DOF order (v, w, phi_y, phi_z) per node: y plane = (v_a, phi_z,a, v_b, phi_z,b) =
  // indices (0, 3, 4, 7); z plane = (w_a, phi_y,a, w_b, phi_y,b) = (1, 2, 5, 6) with
  // theta = -phi_y, i.e. S P S with S = diag(1, -1, 1, -1). Pure copies: exact.
  const CircularSection s{75.8e9, 2789.0, 4.0e-3};
  const double l = kLongElement;
  const Matrix4 P = planar_elastic_stiffness(l, s.bending_stiffness_N_m2());
  const Matrix8 E = element_elastic_stiffness(l, s);
  const std::array<int, 4> y = {0, 3, 4, 7}, z = {1, 2, 5, 6};
  const Eigen::Vector4d S(1, -1, 1, -1);
  Matrix4 Ey, Ez;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Ey(i, j) = E(y[i], y[j]);
      Ez(i, j) = E(z[i], z[j]);
      EXPECT_EQ(E(y[i], z[j]), 0.0) << "y-z coupling at " << y[i] << "," << z[j];
    }
  EXPECT_MATRIX_NEAR(Ey, P, 0.0, 0.0);
  EXPECT_MATRIX_NEAR(Ez, Matrix4(S.asDiagonal() * P * S.asDiagonal()), 0.0, 0.0);
  EXPECT_MATRIX_NEAR(element_mass(l, s),
                     embed_planar(planar_mass(l, s.density_kg_per_m3 * s.area_m2())), 0.0, 0.0);
}

// Rigid-body and constant-curvature fields on the 8 element DOFs [v, w, phi_y, phi_z]_a,b for
// an element of length l (x measured from node a).
Eigen::Matrix<double, 8, 1> field(double v_a, double phiz_a, double v_b, double phiz_b, double w_a,
                                  double phiy_a, double w_b, double phiy_b) {
  Eigen::Matrix<double, 8, 1> r;
  r << v_a, w_a, phiy_a, phiz_a, v_b, w_b, phiy_b, phiz_b;
  return r;
}

TEST(BeamElement, ElasticStiffnessAnnihilatesRigidBodyModesOfBothPlanes) {
  const CircularSection s{75.8e9, 2789.0, 4.0e-3};
  for (double l : {kPaperElement, kLongElement}) {
    const Matrix8 K = element_elastic_stiffness(l, s);
    const std::array<Eigen::Matrix<double, 8, 1>, 4> rigid = {
        field(1, 0, 1, 0, 0, 0, 0, 0),   // y translation
        field(0, 1, l, 1, 0, 0, 0, 0),   // y rotation: v = x, phi_z = dv/dx = 1
        field(0, 0, 0, 0, 1, 0, 1, 0),   // z translation
        field(0, 0, 0, 0, 0, -1, l, -1)  // z rotation: w = x, phi_y = -dw/dx = -1
    };
    for (const auto& r : rigid) {
      // Each entry of K r cancels terms of size |K|max |r|max; 4 terms, each rounded: 8 eps.
      const double tol = 8 * kEps * K.cwiseAbs().maxCoeff() * r.cwiseAbs().maxCoeff();
      EXPECT_LE((K * r).cwiseAbs().maxCoeff(), tol) << r.transpose();
    }
    // The opposite z sign convention (phi_y = +dw/dx) is NOT a rigid mode: w = x with
    // phi_y = +1 is, in planar terms, u = x with theta = -1, whose strain energy r^T K r is
    // 48 EI / l by hand. So the check above can fail.
    const auto wrong = field(0, 0, 0, 0, 0, 1, l, 1);
    EXPECT_NEAR(wrong.dot(K * wrong), 48 * s.bending_stiffness_N_m2() / l,
                1e-13 * 48 * s.bending_stiffness_N_m2() / l);
  }
}

TEST(BeamElement, EnergiesOfClosedFormFields) {
  // Constant curvature u = a x^2 / 2 is reproduced exactly by the cubic Hermite element:
  //   r^T K_e,el r = int EI a^2 = EI a^2 l
  // Unit rigid rotation u = x: r^T K_g,el r = int (u')^2 = l, and r^T M_el r = m int x^2 = m l^3/3.
  // Unit rigid translation: r^T M_el r = m l (the element's mass, per plane), K_g,el r = 0.
  // Tolerances: a few dozen roundings in an 8 x 8 quadratic form: 1e-14 relative.
  const CircularSection s{75.8e9, 2789.0, 4.0e-3};
  const double m = s.density_kg_per_m3 * s.area_m2(), EI = s.bending_stiffness_N_m2(), a = 2.5;
  for (double l : {kPaperElement, kLongElement}) {
    const Matrix8 K = element_elastic_stiffness(l, s), G = element_geometric_stiffness(l),
                  M = element_mass(l, s);
    const auto bend_y = field(0, 0, a * l * l / 2, a * l, 0, 0, 0, 0);
    const auto bend_z = field(0, 0, 0, 0, 0, 0, a * l * l / 2, -a * l);
    EXPECT_NEAR(bend_y.dot(K * bend_y), EI * a * a * l, 1e-14 * EI * a * a * l);
    EXPECT_NEAR(bend_z.dot(K * bend_z), EI * a * a * l, 1e-14 * EI * a * a * l);
    const auto rot_y = field(0, 1, l, 1, 0, 0, 0, 0), rot_z = field(0, 0, 0, 0, 0, -1, l, -1);
    EXPECT_NEAR(rot_y.dot(G * rot_y), l, 1e-14 * l);
    EXPECT_NEAR(rot_z.dot(G * rot_z), l, 1e-14 * l);
    EXPECT_NEAR(rot_y.dot(M * rot_y), m * l * l * l / 3, 1e-14 * m * l * l * l);
    EXPECT_NEAR(rot_z.dot(M * rot_z), m * l * l * l / 3, 1e-14 * m * l * l * l);
    const auto tr_y = field(1, 0, 1, 0, 0, 0, 0, 0), tr_z = field(0, 0, 0, 0, 1, 0, 1, 0);
    EXPECT_NEAR(tr_y.dot(M * tr_y), m * l, 1e-14 * m * l);
    EXPECT_NEAR(tr_z.dot(M * tr_z), m * l, 1e-14 * m * l);
    // 6/5 - 6/5 and l/10 - l/10 cancel exactly in floating point.
    EXPECT_EQ((G * tr_y).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((G * tr_z).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(BeamElement, ShapeSecondDerivativesMatchFiniteDifferencesOfHermitePolynomials) {
  // The central second difference (f(s+h) - 2 f(s) + f(s-h)) / h^2 has truncation error
  // h^2 f''''/12 = 0 for cubics, so only round-off remains: about 4 eps |f| / h^2. With
  // h = l / 8 and |f| <= max(1, l) that is ~ 4 eps * 64 / l^2 ~ 1e-13 of the curvature scale
  // 6 / l^2; tolerance 1e-12 of that scale per column (column scale 6/l^2, 4/l, 6/l^2, 4/l).
  for (double l : {kPaperElement, kLongElement}) {
    const double h = l / 8;
    const Eigen::Vector4d scale(6 / (l * l), 4 / l, 6 / (l * l), 4 / l);
    for (double s : {0.0, 0.1 * l, 0.37 * l, 0.5 * l, 0.83 * l, l}) {
      const RowVector4 fd = (hermite(l, s + h) - 2 * hermite(l, s) + hermite(l, s - h)) / (h * h);
      const RowVector4 g = planar_shape_second_derivative(l, s);
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(g(k), fd(k), 1e-12 * scale(k)) << "l = " << l << ", s = " << s << ", k = " << k;
    }
  }
}

}  // namespace
}  // namespace buckle::model
