// Tests of engine/numerics/input_delay: the exact discrete system of a zero-order hold whose
// commands arrive d = m + f periods late.
//
// Oracle: the continuous system integrated piece by piece over each period with the input
// actually held in each piece (before and after the switch at kT + fT), every piece by its own
// zero-order hold (numerics/zoh_exponential.h over the piece's length) — the definition of the
// delay, not the modified z-transform's formula.

#include "engine/numerics/input_delay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "engine/numerics/zoh_exponential.h"

namespace buckle::numerics {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct System {
  MatrixXd A, B;  // B: 2 delayed columns, then 1 undelayed
};

System random_system(std::mt19937_64& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  System s;
  s.A = MatrixXd::NullaryExpr(5, 5, [&] { return n(g); }) * 400.0;
  s.B = MatrixXd::NullaryExpr(5, 3, [&] { return n(g); });
  return s;
}

// x after `steps` periods, integrated piecewise with the input the hold actually outputs.
VectorXd piecewise(const System& s, double T, double d, const std::vector<Eigen::Vector2d>& u, double w, int steps) {
  const int m = static_cast<int>(std::floor(d));
  const double f = d - m;
  auto command = [&](int k) -> Eigen::Vector2d { return k >= 0 ? u[k] : Eigen::Vector2d::Zero(); };
  VectorXd x = VectorXd::Zero(5);
  auto advance = [&](double dt, const Eigen::Vector2d& c) {
    if (dt <= 0) return;
    const simulate::ZeroOrderHold h = simulate::zero_order_hold(s.A, s.B, dt);
    x = h.E * x + h.G * Eigen::Vector3d(c(0), c(1), w);
  };
  for (int k = 0; k < steps; ++k) {
    advance(f * T, command(k - m - 1));
    advance((1.0 - f) * T, command(k - m));
  }
  return x;
}

VectorXd delayed(const System& s, double T, double d, const std::vector<Eigen::Vector2d>& u, double w, int steps) {
  const simulate::ZeroOrderHold full = simulate::zero_order_hold(s.A, s.B, T);
  const double f = delay_fraction(d);
  const MatrixXd late = f > 0 ? simulate::zero_order_hold(s.A, s.B, (1.0 - f) * T).G : MatrixXd();
  const DelayedHold h = delay_inputs(full.E, full.G, late, 2, d);
  EXPECT_EQ(h.E.rows(), 5 + 2 * delay_buffers(d));
  VectorXd z = VectorXd::Zero(h.E.rows());
  for (int k = 0; k < steps; ++k) z = h.E * z + h.G * Eigen::Vector3d(u[k](0), u[k](1), w);
  return z.head(5);
}

TEST(InputDelay, MatchesThePiecewiseIntegrationOfTheLateHold) {
  std::mt19937_64 g(7);
  for (int trial = 0; trial < 3; ++trial) {
    System s = random_system(g);
    // Make A stable enough that 12 periods stay bounded: shift its spectrum left.
    const double shift = Eigen::EigenSolver<MatrixXd>(s.A).eigenvalues().real().maxCoeff();
    s.A -= (shift + 50.0) * MatrixXd::Identity(5, 5);
    const double T = 1e-3;
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<Eigen::Vector2d> u(12);
    for (auto& c : u) c = Eigen::Vector2d(n(g), n(g));
    for (double d : {0.0, 0.25, 0.9, 1.0, 1.5, 2.0, 3.75}) {
      const VectorXd a = piecewise(s, T, d, u, 0.7, 12);
      const VectorXd b = delayed(s, T, d, u, 0.7, 12);
      EXPECT_LE((a - b).norm(), 1e-12 * (1.0 + a.norm())) << "d = " << d;
    }
  }
}

TEST(InputDelay, AWrongDelayGivesAWrongState) {
  // The oracle can tell delays apart: 1.0 and 0.9 samples, 1 and 2 samples differ.
  std::mt19937_64 g(11);
  System s = random_system(g);
  const double shift = Eigen::EigenSolver<MatrixXd>(s.A).eigenvalues().real().maxCoeff();
  s.A -= (shift + 50.0) * MatrixXd::Identity(5, 5);
  std::vector<Eigen::Vector2d> u(8, Eigen::Vector2d(1.0, -0.5));
  u[0] = Eigen::Vector2d(3.0, 2.0);
  const VectorXd exact = piecewise(s, 1e-3, 1.0, u, 0.0, 8);
  EXPECT_GT((delayed(s, 1e-3, 0.9, u, 0.0, 8) - exact).norm(), 1e-6 * exact.norm());
  EXPECT_GT((delayed(s, 1e-3, 2.0, u, 0.0, 8) - exact).norm(), 1e-6 * exact.norm());
}

TEST(InputDelay, BuffersAndFractions) {
  EXPECT_EQ(delay_buffers(0.0), 0);
  EXPECT_EQ(delay_buffers(0.3), 1);
  EXPECT_EQ(delay_buffers(1.0), 1);
  EXPECT_EQ(delay_buffers(1.5), 2);
  EXPECT_DOUBLE_EQ(delay_fraction(2.25), 0.25);
  EXPECT_THROW(delay_buffers(-0.1), std::invalid_argument);
  EXPECT_THROW(delay_buffers(NAN), std::invalid_argument);
  const MatrixXd C = MatrixXd::Ones(3, 4);
  const MatrixXd out = delayed_outputs(C, 2, 1.5);
  EXPECT_EQ(out.cols(), 8);
  EXPECT_EQ(out.leftCols(4), C);
  EXPECT_TRUE(out.rightCols(4).isZero(0.0));
}

TEST(InputDelay, NoDelayIsTheHoldItself) {
  const MatrixXd E = MatrixXd::Random(4, 4), G = MatrixXd::Random(4, 3);
  const DelayedHold h = delay_inputs(E, G, MatrixXd(), 2, 0.0);
  EXPECT_EQ(h.E, E);
  EXPECT_EQ(h.G, G);
}

}  // namespace
}  // namespace buckle::numerics
