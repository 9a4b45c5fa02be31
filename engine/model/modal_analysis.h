#pragma once
// Natural frequencies and mass-normalised mode shapes of the unloaded (F_x = 0) or loaded
// structure: (K_e - F K_g) phi = omega^2 M phi, per bending plane (the planes are uncoupled).

#include <Eigen/Dense>
#include <vector>

#include "engine/model/fe_model.h"

namespace buckle::model {

struct PlaneModes {
  Eigen::VectorXd omega_rad_per_s;  // [k] ascending
  Eigen::MatrixXd shapes;           // [2N x k] plane-local, phi^T M phi = 1
};

// Lowest `count` modes of one plane at axial load F (F below the plane's critical load), by
// sparse shift-invert (numerics/sparse_eigen.h). Throws std::runtime_error if K_e - F K_g is not
// positive definite.
PlaneModes plane_modes(const PlaneModel& plane, int count, double axial_load_N = 0.0);

// All 2N modes of one plane, dense (for damping matrices and reference checks; N small).
PlaneModes plane_modes_dense(const PlaneModel& plane, double axial_load_N = 0.0);

// Lowest `count` natural frequencies of the full model in Hz, both planes merged and sorted
// (a symmetric model therefore lists every frequency twice).
Eigen::VectorXd natural_frequencies_Hz(const FeModel& model, int count);

// Highest natural frequency of a plane in rad/s (Lanczos on K_e x = lambda M x).
double highest_omega_rad_per_s(const PlaneModel& plane);

}  // namespace buckle::model
