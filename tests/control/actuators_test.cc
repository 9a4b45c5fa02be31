// Tests of the piezo stack actuator model (engine/control/actuators.h): force distribution over
// the three stacks of a support (round trip, least peak force against a brute-force search) and
// direction-keeping saturation on the hexagon of deliverable forces.

#include "engine/control/actuators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "tests/support/uniform_random.h"

namespace buckle::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using test::Uniform;

Eigen::Vector2d direction(double deg) { return {std::cos(deg * kDeg), std::sin(deg * kDeg)}; }

const double kAngles[] = {0.0, 17.0, 90.0, 234.0, -45.0, 1000.0};

// support_force(stack_forces(F)) = F: E f = F with E E^T = (3/2) I and the common-mode shift
// in the null space of E; a few roundings of O(|F|): 1e-14 relative.
TEST(Actuators, StackForcesReproduceTheSupportForce) {
  Uniform u(20240601);
  for (const double a1 : kAngles) {
    for (int k = 0; k < 200; ++k) {
      const double scale = std::pow(10.0, 3 * u.next());  // 1e-3 .. 1e3 N
      const Eigen::Vector2d F(scale * u.next(), scale * u.next());
      const Eigen::Vector2d back = support_force(stack_forces(F, a1), a1);
      EXPECT_LT((back - F).norm(), 1e-14 * F.norm()) << "a1 = " << a1 << ", F = " << F.transpose();
    }
  }
  EXPECT_EQ(stack_forces(Eigen::Vector2d::Zero(), 30.0), Eigen::Vector3d::Zero());
}

// Every f with E f = F is f_0 + c (1, 1, 1) (the null space of the 2 x 3 matrix E is the common
// mode, sum e_i = 0), so the least peak force is a 1-D minimisation over c. Brute force on a
// grid of 20001 shifts over [-2 |F|, 2 |F|] (spacing 2e-4 |F|): nothing on the grid beats the
// engine's distribution (up to rounding, 1e-14 |F|), and the engine is not worse than the grid's
// best by more than the grid spacing (peak is 1-Lipschitz in c).
TEST(Actuators, DistributionMinimisesThePeakStackForce) {
  Uniform u(7);
  for (const double a1 : kAngles) {
    for (int k = 0; k < 25; ++k) {
      const Eigen::Vector2d F(10 * u.next(), 10 * u.next());
      const Eigen::Vector3d f = stack_forces(F, a1);
      const double peak = f.cwiseAbs().maxCoeff();
      const double n = F.norm(), step = 4 * n / 20000;
      double best = INFINITY;
      for (int i = 0; i <= 20000; ++i) {
        const double c = -2 * n + i * step;
        best = std::min(best, (f.array() + c).abs().maxCoeff());
      }
      SCOPED_TRACE("a1 = " + std::to_string(a1) + ", F = (" + std::to_string(F(0)) + ", " +
                   std::to_string(F(1)) + ")");
      EXPECT_GE(best, peak - 1e-14 * n);
      EXPECT_LE(peak, best + step);
      // The optimum balances the extremes: max f = -min f.
      EXPECT_NEAR(f.maxCoeff(), -f.minCoeff(), 1e-14 * n);
    }
  }
}

// Saturation with limit L, first stack at 0 degrees: the deliverable forces form the hexagon
// E [-L, L]^3 with vertices 2L at 0, 60, 120, ... degrees and edge midpoints sqrt(3) L at 30,
// 90, ... degrees. A demand far outside (10 L) in direction theta is scaled onto the boundary
// in the same direction: magnitude 2L at 0 and 60, sqrt(3) L at 30 and 90 degrees; the peak
// stack force is then exactly L. Rounding: 1e-14 relative.
TEST(Actuators, SaturationKeepsTheDirectionAndLandsOnTheHexagon) {
  const double L = 25.0;
  struct Case {
    double theta_deg, magnitude;
  };
  for (const Case c : {Case{0, 2 * L}, Case{30, std::sqrt(3.0) * L}, Case{60, 2 * L},
                       Case{90, std::sqrt(3.0) * L}, Case{180, 2 * L}, Case{270, std::sqrt(3.0) * L}}) {
    SCOPED_TRACE("theta = " + std::to_string(c.theta_deg));
    const Eigen::Vector2d demand = 10 * L * direction(c.theta_deg);
    const Eigen::Vector2d out = saturate_support_force(demand, L, 0.0);
    EXPECT_NEAR(out.norm(), c.magnitude, 1e-14 * c.magnitude);
    const Eigen::Vector2d e = direction(c.theta_deg);
    EXPECT_NEAR(e(0) * out(1) - e(1) * out(0), 0.0, 1e-14 * L) << "direction kept";
    EXPECT_GT(out.dot(e), 0.0);
    EXPECT_NEAR(stack_forces(out, 0.0).cwiseAbs().maxCoeff(), L, 1e-14 * L);
  }
  // The hexagon turns with the stacks: with the first stack at 30 degrees, 30 is a vertex.
  EXPECT_NEAR(saturate_support_force(10 * L * direction(30), L, 30.0).norm(), 2 * L, 1e-14 * L);
  EXPECT_NEAR(saturate_support_force(10 * L * direction(0), L, 30.0).norm(), std::sqrt(3.0) * L, 1e-14 * L);
}

// Below the limit the demand passes unchanged (bit for bit); limit 0 (or negative) means
// unlimited.
TEST(Actuators, DemandsWithinTheLimitAndUnlimitedStacksPassUnchanged) {
  const double L = 25.0;
  for (const double a1 : kAngles) {
    for (const double theta : {0.0, 30.0, 45.0, 77.0, 200.0}) {
      const Eigen::Vector2d inside = 0.99 * std::sqrt(3.0) * L * direction(theta);  // inside the incircle
      EXPECT_EQ(saturate_support_force(inside, L, a1), inside);
      const Eigen::Vector2d huge = 1e6 * direction(theta);
      EXPECT_EQ(saturate_support_force(huge, 0.0, a1), huge);
      EXPECT_EQ(saturate_support_force(huge, -1.0, a1), huge);
    }
  }
  // Exactly on a vertex: peak = L, not above it, so unchanged.
  const Eigen::Vector2d vertex = 2 * L * direction(0);
  EXPECT_NEAR(stack_forces(vertex, 0.0).cwiseAbs().maxCoeff(), L, 1e-14 * L);
  EXPECT_LT((saturate_support_force(vertex, L, 0.0) - vertex).norm(), 1e-14 * L);
}

}  // namespace
}  // namespace buckle::control
