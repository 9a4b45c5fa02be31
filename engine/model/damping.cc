#include "engine/model/damping.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"

namespace buckle::model {

RayleighFit fit_rayleigh(double w1, double z1, double w2, double z2) {
  const double d = w2 * w2 - w1 * w1;
  return {2.0 * w1 * w2 * (z1 * w2 - z2 * w1) / d, 2.0 * (z2 * w2 - z1 * w1) / d};
}

std::string RayleighCheck::describe() const {
  std::ostringstream s;
  s << "Rayleigh fit alpha = " << fit.alpha_per_s << " 1/s, beta = " << fit.beta_s << " s";
  if (negative_modes == 0) {
    s << " gives every mode zeta > 0 (lowest " << lowest_ratio << ")";
  } else {
    s << " gives " << negative_modes << " modes negative damping: from mode "
      << first_negative_mode << " (zeta = 0 at " << zero_crossing_rad_per_s / (2 * std::numbers::pi)
      << " Hz) up to zeta = " << lowest_ratio << " at "
      << omega_at_lowest / (2 * std::numbers::pi) << " Hz";
  }
  return s.str();
}

namespace {

// Plane sizes up to this use all 2N dense modes; above it (N > 300) the check uses Lanczos for
// the fitted modes, the highest mode and the count of modes below the zero crossing, since a
// dense eigendecomposition grows as N^3 (about 1.5 min at N = 2001).
constexpr int kDenseCheckLimit = 600;

RayleighCheck check_dense(const PlaneModel& plane, const DampingParameters& damping) {
  const PlaneModes modes = plane_modes_dense(plane);
  const Eigen::VectorXd& w = modes.omega_rad_per_s;
  RayleighCheck c;
  c.omega_1 = w(0);
  c.omega_2 = w(1);
  c.omega_max = w(w.size() - 1);
  c.fit = fit_rayleigh(w(0), damping.zeta_1, w(1), damping.zeta_2);
  if (c.fit.alpha_per_s * c.fit.beta_s < 0)
    c.zero_crossing_rad_per_s = std::sqrt(-c.fit.alpha_per_s / c.fit.beta_s);
  c.lowest_ratio = c.fit.ratio(w(0));
  c.omega_at_lowest = w(0);
  for (int j = 0; j < w.size(); ++j) {
    const double z = c.fit.ratio(w(j));
    if (z < c.lowest_ratio) {
      c.lowest_ratio = z;
      c.omega_at_lowest = w(j);
    }
    if (z < 0) {
      if (c.negative_modes == 0) c.first_negative_mode = j + 1;
      ++c.negative_modes;
    }
  }
  return c;
}

// Number of modes with omega < omega_0, by Lanczos with a growing count.
int modes_below(const PlaneModel& plane, double omega_0) {
  const int n = static_cast<int>(plane.M.rows());
  for (int count = 8;; count = std::min(2 * count, n - 1)) {
    const PlaneModes m = plane_modes(plane, count);
    int below = 0;
    while (below < count && m.omega_rad_per_s(below) < omega_0) ++below;
    if (below < count || count == n - 1) return below;
  }
}

RayleighCheck check_sparse(const PlaneModel& plane, const DampingParameters& damping) {
  const PlaneModes low = plane_modes(plane, 2);
  RayleighCheck c;
  c.omega_1 = low.omega_rad_per_s(0);
  c.omega_2 = low.omega_rad_per_s(1);
  c.omega_max = highest_omega_rad_per_s(plane);
  c.fit = fit_rayleigh(c.omega_1, damping.zeta_1, c.omega_2, damping.zeta_2);
  const double a = c.fit.alpha_per_s, b = c.fit.beta_s;
  const int n = static_cast<int>(plane.M.rows());
  if (a * b < 0) c.zero_crossing_rad_per_s = std::sqrt(-a / b);
  // zeta(omega) < 0  <=>  a + b omega^2 < 0: above omega_0 if b < 0 < a, below it if a < 0 < b.
  if (a < 0 && b < 0) {
    c.negative_modes = n;
    c.first_negative_mode = 1;
  } else if (b < 0 && a > 0) {
    const int below = modes_below(plane, c.zero_crossing_rad_per_s);
    c.negative_modes = n - below;
    c.first_negative_mode = c.negative_modes > 0 ? below + 1 : 0;
  } else if (a < 0 && b > 0) {
    c.negative_modes = modes_below(plane, c.zero_crossing_rad_per_s);
    c.first_negative_mode = c.negative_modes > 0 ? 1 : 0;
  }
  // zeta is monotone when a b < 0 (extreme at omega_1 or omega_max) and convex otherwise; the
  // lowest of modes 1, 2 and the highest is the exact minimum in the first case.
  c.lowest_ratio = c.fit.ratio(c.omega_1);
  c.omega_at_lowest = c.omega_1;
  for (double w : {c.omega_2, c.omega_max})
    if (c.fit.ratio(w) < c.lowest_ratio) {
      c.lowest_ratio = c.fit.ratio(w);
      c.omega_at_lowest = w;
    }
  return c;
}

}  // namespace

RayleighCheck check_rayleigh(const PlaneModel& plane, const DampingParameters& damping) {
  return plane.M.rows() <= kDenseCheckLimit ? check_dense(plane, damping) : check_sparse(plane, damping);
}

Eigen::VectorXd damping_ratios(const DampingParameters& damping, const RayleighFit& fit,
                               const Eigen::VectorXd& w) {
  Eigen::VectorXd z(w.size());
  for (int j = 0; j < w.size(); ++j) {
    if (damping.model == DampingModel::rayleigh)
      z(j) = fit.ratio(w(j));
    else
      z(j) = j == 0 ? damping.zeta_1 : j == 1 ? damping.zeta_2 : damping.zeta_higher;
  }
  return z;
}

Eigen::MatrixXd damping_matrix(const PlaneModel& plane, const DampingParameters& damping) {
  const Eigen::MatrixXd M(plane.M);
  if (damping.model == DampingModel::rayleigh) {
    const RayleighCheck c = check_rayleigh(plane, damping);
    if (c.negative_modes > 0 && !damping.allow_negative)
      throw InvalidParameter("model.damping.model", "rayleigh",
                             c.describe() +
                                 "; refused. Use model = \"modal\", or set allow_negative = true "
                                 "to simulate it anyway");
    return c.fit.alpha_per_s * M + c.fit.beta_s * Eigen::MatrixXd(plane.K_e);
  }
  const PlaneModes modes = plane_modes_dense(plane);
  const Eigen::VectorXd z = damping_ratios(damping, RayleighFit{}, modes.omega_rad_per_s);
  const Eigen::MatrixXd MPhi = M * modes.shapes;
  const Eigen::VectorXd c = 2.0 * z.cwiseProduct(modes.omega_rad_per_s);
  Eigen::MatrixXd D = MPhi * c.asDiagonal() * MPhi.transpose();
  return 0.5 * (D + D.transpose());
}

}  // namespace buckle::model
