#include "engine/control/actuators.h"

#include <cmath>
#include <numbers>

namespace buckle::control {

StackDirections stack_directions(double a1_deg) {
  StackDirections E;
  for (int i = 0; i < 3; ++i) {
    const double a = (a1_deg + 120.0 * i) * std::numbers::pi / 180.0;
    E(0, i) = std::cos(a);
    E(1, i) = std::sin(a);
  }
  return E;
}

Eigen::Vector3d stack_forces(const Eigen::Vector2d& F, double a1_deg) { return stack_forces(F, stack_directions(a1_deg)); }

Eigen::Vector3d stack_forces(const Eigen::Vector2d& F, const StackDirections& E) {
  Eigen::Vector3d f = (2.0 / 3.0) * E.transpose() * F;  // E E^T = (3/2) I
  const double shift = 0.5 * (f.maxCoeff() + f.minCoeff());
  return f.array() - shift;
}

Eigen::Vector2d support_force(const Eigen::Vector3d& f, double a1_deg) { return stack_directions(a1_deg) * f; }

Eigen::Vector3d stack_strokes(const Eigen::Vector2d& r, double a1_deg) { return stack_strokes(r, stack_directions(a1_deg)); }

Eigen::Vector3d stack_strokes(const Eigen::Vector2d& r, const StackDirections& E) { return E.transpose() * r; }

Eigen::Vector2d saturate_support_force(const Eigen::Vector2d& demand, double limit, double a1_deg) {
  if (limit <= 0.0) return demand;
  const double peak = stack_forces(demand, a1_deg).cwiseAbs().maxCoeff();
  return peak > limit ? Eigen::Vector2d(demand * (limit / peak)) : demand;
}

}  // namespace buckle::control
