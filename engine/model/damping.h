#pragma once
// Damping matrix D of eq. (2) and the check of what a damping model does to every mode.
//
// Rayleigh (paper §2.2): D = alpha M + beta K_e, with alpha, beta fitted so that the first two
// bending modes of a plane get zeta_1 and zeta_2:
//   zeta(omega) = alpha / (2 omega) + beta omega / 2
//   beta  = 2 (zeta_2 omega_2 - zeta_1 omega_1) / (omega_2^2 - omega_1^2)     [s]
//   alpha = 2 omega_1 omega_2 (zeta_1 omega_2 - zeta_2 omega_1) / (omega_2^2 - omega_1^2) [1/s]
// For Table 1 (zeta_1 = 1.5 % > zeta_2 omega_2 / omega_1) beta < 0, so zeta(omega) falls through
// zero at omega_0 = sqrt(-alpha / beta) and every mode above it is negatively damped (the stiff
// spring/extension modes in the MHz range most of all). Such a fit is refused unless the study
// sets damping.allow_negative.
//
// Modal (default): D = M Phi diag(2 zeta_j omega_j) Phi^T M over all 2N modes of a plane
// (Phi^T M Phi = I), zeta_1 and zeta_2 for the first two bending modes, zeta_higher for all
// others; every mode gets exactly its stated ratio and none is negative.

#include <Eigen/Dense>
#include <string>

#include "engine/model/fe_model.h"

namespace buckle::model {

struct RayleighFit {
  double alpha_per_s = 0.0;
  double beta_s = 0.0;
  double ratio(double omega_rad_per_s) const {
    return alpha_per_s / (2.0 * omega_rad_per_s) + beta_s * omega_rad_per_s / 2.0;
  }
};

RayleighFit fit_rayleigh(double omega_1, double zeta_1, double omega_2, double zeta_2);

// The outcome of examining a Rayleigh fit on one plane, mode by mode.
struct RayleighCheck {
  RayleighFit fit;
  double omega_1 = 0, omega_2 = 0;     // rad/s, the fitted modes
  double omega_max = 0;                // rad/s, highest mode of the plane
  double zero_crossing_rad_per_s = 0;  // omega where zeta = 0 (0 if none)
  double lowest_ratio = 0;             // min over all modes of zeta_j
  double omega_at_lowest = 0;          // rad/s
  int negative_modes = 0;              // number of modes with zeta_j < 0
  int first_negative_mode = 0;         // 1-based mode number (0 if none)
  std::string describe() const;        // one-line human summary
};

// Examines the Rayleigh fit of `damping` on `plane` over all 2N modes: dense eigenvalues up to
// 2N = 600, above that Lanczos for the fitted and the highest mode and a count of the modes
// below the zero crossing (exact counts; lowest_ratio exact whenever some mode is negative).
RayleighCheck check_rayleigh(const PlaneModel& plane, const DampingParameters& damping);

// Damping ratios that the chosen model gives the modes with circular frequencies omega
// (ascending, the plane's modes).
Eigen::VectorXd damping_ratios(const DampingParameters& damping, const RayleighFit& fit,
                               const Eigen::VectorXd& omega_rad_per_s);

// Dense [2N x 2N] damping matrix of one plane. Throws InvalidParameter on
// model.damping.model if a Rayleigh fit gives a negative ratio and allow_negative is false.
Eigen::MatrixXd damping_matrix(const PlaneModel& plane, const DampingParameters& damping);

}  // namespace buckle::model
