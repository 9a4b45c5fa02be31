// RHP poles and zeros of the plane's single-input loops and the sensitivity floor
// (engine/simulate/plant_zeros.h): the zero against the sign change of the transfer function
// evaluated in long double, against Octave's zero (SLICOT AB08ND) and the full pencil (both
// good to ~1e-4 here), mesh convergence, and the numbers measured outside buckle (p = 897 1/s,
// z = 1820 1/s at 1.5 F_cr).

#include "engine/simulate/plant_zeros.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/simulate/simulate_test_support.h"
#include "tests/support/paths.h"
#include "tests/support/temp_dir.h"

namespace buckle::simulate {
namespace {
using namespace test_support;
using cd = std::complex<double>;

// The smallest real RHP zero and the largest real RHP pole of a channel.
double real_zero(const ChannelPolesZeros& c) {
  for (const cd& z : c.rhp_zeros)
    if (z.imag() == 0) return z.real();
  return NAN;
}

TEST(PlantZeros, InvariantZerosOfASmallSystemAreTheTransferFunctionsZeros) {
  // G(s) = (s - 2)(s + 3) / ((s + 1)(s + 4)(s + 5)): zeros 2 and -3, in a companion realisation.
  Eigen::MatrixXd A(3, 3);
  A << 0, 1, 0, 0, 0, 1, -20, -29, -10;  // (s+1)(s+4)(s+5) = s^3 + 10 s^2 + 29 s + 20
  Eigen::VectorXd b(3), c(3);
  b << 0, 0, 1;
  c << -6, 1, 1;  // (s - 2)(s + 3) = s^2 + s - 6
  std::vector<cd> z = invariant_zeros(A, b, c);
  ASSERT_EQ(z.size(), 2u);
  std::sort(z.begin(), z.end(), [](cd x, cd y) { return x.real() < y.real(); });
  EXPECT_NEAR(z[0].real(), -3.0, 1e-12);
  EXPECT_NEAR(z[1].real(), 2.0, 1e-12);
  EXPECT_EQ(z[0].imag(), 0.0);
}

TEST(PlantZeros, FloorIsTheProductFormula) {
  ChannelPolesZeros c;
  c.rhp_poles = {cd(900, 0)};
  c.rhp_zeros = {cd(1800, 0), cd(20000, 0)};
  const double tau = 1.5e-4;
  EXPECT_DOUBLE_EQ(sensitivity_floor(c, tau), (1800.0 + 900) / (1800.0 - 900) * std::exp(900 * tau));
  c.rhp_zeros.clear();
  EXPECT_DOUBLE_EQ(sensitivity_floor(c, tau), std::exp(900 * tau));
  c.rhp_poles.clear();
  EXPECT_DOUBLE_EQ(sensitivity_floor(c, tau), 1.0);
  EXPECT_DOUBLE_EQ(loop_delay_s(1.0, 1e-4), 1.5e-4);
}

TEST(PlantZeros, PaperBeamAtOneAndAHalfFcrMatchesTheOutsideMeasurement) {
  const auto m = paper_model();
  const PlanarPlant plant = build_planar_plant(*m, model::Plane::y, 0.0);
  const std::vector<ChannelPolesZeros> ch = channel_poles_zeros(plant, 1.5 * m->F_cr_N);
  ASSERT_EQ(ch.size(), 2u);
  // Mode 1 is symmetric: its pole is the symmetric loop's, not the antisymmetric one's, and the
  // antisymmetric loop has no RHP pole (its decoupling zero at mode 1's pole is dropped).
  ASSERT_EQ(ch[0].rhp_poles.size(), 1u);
  EXPECT_TRUE(ch[1].rhp_poles.empty());
  EXPECT_NEAR(ch[0].rhp_poles[0].real(), 897.0, 1.0);
  EXPECT_NEAR(real_zero(ch[0]), 1820.0, 5.0);
  EXPECT_NEAR(real_zero(ch[0]) / (2 * std::numbers::pi), 289.0, 1.0);
  for (const cd& z : ch[1].rhp_zeros) EXPECT_GT(std::abs(z - ch[0].rhp_poles[0]), 1.0) << z;
  // >= 3.4 at 1.5 F_cr for one sample of delay at 10 kHz (tau = 1.5 T), to the 2 digits given.
  EXPECT_NEAR(sensitivity_floor(ch[0], loop_delay_s(1.0, 1e-4)), 3.4, 0.05);
}

// Octave: zero(ss(A, b, c, 0)) (octave-control's transmission zeros, SLICOT AB08ND) and eig(A)
// on the matrices this code uses.
TEST(PlantZeros, AgreesWithOctaveZero) {
  if (std::system("command -v octave-cli > /dev/null 2>&1") != 0) GTEST_SKIP() << "octave-cli not installed";
  const auto m = paper_model();
  const PlanarPlant plant = build_planar_plant(*m, model::Plane::y, 0.0);
  test::TempDir dir;
  for (double ratio : {1.5, 2.0}) {
    const double F = ratio * m->F_cr_N;
    const Eigen::MatrixXd A = plant.system_matrix(F);
    const Eigen::VectorXd b = plant.B.leftCols(2) * Eigen::Vector2d(1, 1);
    const Eigen::VectorXd c = plant.C_out.topRows(2).transpose() * Eigen::Vector2d(1, 1);
    {
      std::ofstream f(dir.file("abc.txt"));
      f.precision(17);
      for (int i = 0; i < A.rows(); ++i) {
        for (int j = 0; j < A.cols(); ++j) f << A(i, j) << ' ';
        f << b(i) << ' ' << c(i) << '\n';
      }
    }
    const std::string script =
        "pkg load control; M = load('" + dir.file("abc.txt") + "'); n = rows(M); A = M(:, 1:n); "
        "b = M(:, n + 1); c = M(:, n + 2)'; z = zero(ss(A, b, c, 0)); "
        "z = z(abs(imag(z)) < 1e-9 * abs(z) & real(z) > 0 & abs(z) < 1e4); p = eig(A); "
        "p = p(real(p) > 0 & imag(p) == 0); printf('%.17g %.17g\\n', min(z), max(p));";
    const test::CommandResult r = test::run_command("octave-cli --no-gui --norc --eval \"" + script + "\"", false);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::istringstream in(r.output);
    double z_octave = NAN, p_octave = NAN;
    in >> z_octave >> p_octave;
    const ChannelPolesZeros sym = channel_poles_zeros(plant, F)[0];
    ASSERT_EQ(sym.rhp_poles.size(), 1u);
    const double z = real_zero(sym), p = sym.rhp_poles[0].real();
    // AB08ND on this stiff plane (||A||_1 ~ 1e7 against z ~ 2e3) errs by ~1e-4 relative (1.2e-4
    // at 1.5 F_cr, 3.5e-5 at 2.0 F_cr: the long-double test below says which value is right).
    EXPECT_NEAR(z, z_octave, 3e-4 * z_octave) << ratio;
    EXPECT_NEAR(p, p_octave, 1e-9 * p_octave) << ratio;
    // The floor from Octave's z and p by the formula, tau = 1.5 T: as close as z allows.
    const double tau = 1.5e-4;
    const double floor_octave = (z_octave + p_octave) / (z_octave - p_octave) * std::exp(p_octave * tau);
    EXPECT_NEAR(sensitivity_floor(sym, tau), floor_octave, 1e-3 * floor_octave) << ratio;
    std::printf("F = %.1f F_cr: z = %.3f (Octave %.3f), p = %.3f (Octave %.3f), floor %.4f\n", ratio, z, z_octave, p,
                p_octave, sensitivity_floor(sym, tau));
  }
}

// G(s) = c (sI - A)^-1 b in long double (Eigen's LU in 64-bit mantissa arithmetic) changes sign
// at the zero: bisection on it, independent of the modal model and the secant refinement.
long double transfer_long_double(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c,
                                 long double s) {
  using ld = long double;
  Eigen::Matrix<ld, Eigen::Dynamic, Eigen::Dynamic> R = -A.cast<ld>();
  R.diagonal().array() += s;
  const Eigen::Matrix<ld, Eigen::Dynamic, 1> x = R.partialPivLu().solve(b.cast<ld>());
  return c.cast<ld>().dot(x);
}

TEST(PlantZeros, ZeroIsWhereTheTransferFunctionChangesSignInLongDouble) {
  const auto m = paper_model();
  const PlanarPlant plant = build_planar_plant(*m, model::Plane::y, 0.0);
  for (double ratio : {1.5, 2.0}) {
    const Eigen::MatrixXd A = plant.system_matrix(ratio * m->F_cr_N);
    const Eigen::VectorXd b = plant.B.leftCols(2) * Eigen::Vector2d(1, 1);
    const Eigen::VectorXd c = plant.C_out.topRows(2).transpose() * Eigen::Vector2d(1, 1);
    long double lo = 1700, hi = 2000;
    const long double g_lo = transfer_long_double(A, b, c, lo);
    ASSERT_LT(g_lo * transfer_long_double(A, b, c, hi), 0) << "one sign change in [1700, 2000]";
    for (int k = 0; k < 50; ++k) {
      const long double mid = 0.5L * (lo + hi);
      ((transfer_long_double(A, b, c, mid) < 0) == (g_lo < 0) ? lo : hi) = mid;
    }
    const double z = real_zero(channel_poles_zeros(plant, ratio * m->F_cr_N)[0]);
    EXPECT_NEAR(z, static_cast<double>(lo), 1e-9 * z) << ratio;
    // The full pencil (invariant_zeros) finds it too, to its ~1e-3 (1.3e-3 at 2.0 F_cr; plant_zeros.h).
    double nearest = INFINITY;
    for (const cd& q : invariant_zeros(A, b, c)) nearest = std::min(nearest, std::abs(q - cd(z, 0)));
    EXPECT_LT(nearest, 2e-3 * z) << ratio;
  }
}

TEST(PlantZeros, ZeroAndFloorAreMeshConverged) {
  double z35 = NAN;
  for (int nodes : {35, 51, 71}) {
    const auto m = small_model(nodes);
    const PlanarPlant plant = build_planar_plant(*m, model::Plane::y, 0.0);
    const ChannelPolesZeros sym = channel_poles_zeros(plant, 1.5 * m->F_cr_N)[0];
    const double z = real_zero(sym);
    if (nodes == 35) z35 = z;
    EXPECT_NEAR(z, z35, 1e-3 * z35) << nodes;
    EXPECT_NEAR(sensitivity_floor(sym, 1.5e-4), 3.36, 0.01) << nodes;
  }
}

TEST(PlantZeros, AsymmetricPlaneLetsBothLoopsSeeModeOne) {
  // Support B's rotational spring 20 % stiffer: the plane is no longer symmetric, and mode 1
  // reaches the antisymmetric loop too.
  model::BeamColumnParameters p = paper_parameters();
  p.support_B.k_r_z *= 1.2;
  p.support_B.k_r_y *= 1.2;
  const model::StructuralModel m = model::build_structural_model(p);
  const PlanarPlant plant = build_planar_plant(m, model::Plane::y, 0.0);
  const std::vector<ChannelPolesZeros> ch = channel_poles_zeros(plant, 1.5 * m.F_cr_N);
  ASSERT_EQ(ch[0].rhp_poles.size(), 1u);
  ASSERT_EQ(ch[1].rhp_poles.size(), 1u);
  EXPECT_EQ(ch[0].rhp_poles[0], ch[1].rhp_poles[0]);
}

}  // namespace
}  // namespace buckle::simulate
