#include "engine/model/damping.h"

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

RayleighCheck check_rayleigh(const PlaneModel& plane, const DampingParameters& damping) {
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
