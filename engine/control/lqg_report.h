#pragma once
// What the integral LQG kind designed at one load, per plane (integral_lqg.h): the discrete
// design model, the LQR and Kalman gains with their DARE reports, for `buckle design` and
// /nominal. Units as in integral_lqg.h.

#include <Eigen/Dense>
#include <array>

#include "engine/numerics/dare.h"

namespace buckle::control {

struct LqgPlaneReport {
  int modes = 0;            // k
  int model_states = 0;     // n_z: the discrete design model's states (without the integrator)
  // Discrete design model (exact ZOH, delay buffers): z+ = Phi z + Gamma u + Gamma_w w, y = H z.
  Eigen::MatrixXd Phi, Gamma, Gamma_w, H;
  Eigen::RowVector2d integral_row = Eigen::RowVector2d::Zero();  // m^T: q_1 = m^T y (2-mode modal filter)
  Eigen::Matrix2d static_correction = Eigen::Matrix2d::Zero();   // D_res [strain / N]
  Eigen::MatrixXd Phi_aug, Gamma_aug;  // the LQR's augmented model [z; x_i] (integral_lqg.h)
  Eigen::MatrixXd Q, R;     // LQR weights of the augmented model [z; x_i]
  Eigen::MatrixXd W, V;     // process noise covariance of w [k x k], measurement noise [2 x 2]
  Eigen::MatrixXd K;        // [2 x (n_z + 1)]: u = -K [z; x_i]
  Eigen::MatrixXd L;        // [n_z x 2]: current-estimator gain
  numerics::DareResult lqr, kalman;
  double loop_spectral_radius = 0;  // design model closed by the law (must be < 1)
  Eigen::VectorXcd loop_poles;      // its eigenvalues (z domain)
};

struct LqgReport {
  std::array<LqgPlaneReport, 2> planes;  // y, z
};

}  // namespace buckle::control
