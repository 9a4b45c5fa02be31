#pragma once
// Integral LQR of paper §3.2 (eq. 16-24).
//
// Augmented state (eq. 17): x = [q_m; dq_m/dt; x_i] with x_i = integral of q_m (eq. 16), order
// [q1y q1z q2y q2z | rates | integrals]. Augmented system (eq. 19):
//   A(F) = [A_m(F) 0; [I 0] 0]  [12 x 12],  B = [B_m; 0]  [12 x 4]
// Control law u = -K_LQR(F) x (eq. 22) with K_LQR = R^-1 B^T P (eq. 23), P the stabilising
// solution of the CARE (eq. 24). For ControllerKind::lqr the integral states are dropped
// (8 x 8 design, eq. 14) and the gain is returned padded with zero integral columns, so that
// every controller has the same [4 x 12] gain layout. The CARE is solved plane by plane
// (plane_care.h): the model and the diagonal weights never couple y and z.

#include <Eigen/Dense>

#include "engine/numerics/care.h"
#include "engine/control/controller_parameters.h"
#include "engine/control/modal_model.h"

namespace buckle::control {

using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Matrix12x4 = Eigen::Matrix<double, 12, 4>;
using Gain = Eigen::Matrix<double, 4, 12>;

struct AugmentedSystem {
  Matrix12 A;
  Matrix12x4 B;
};

AugmentedSystem augment(const ReducedModel& reduced, double axial_load_N);  // eq. (19)

// Q = diag of the named weights in state order [12 x 12]; R = diag(r_1..r_4) [4 x 4].
Matrix12 state_weight_matrix(const StateWeights& q);
Matrix4 input_weight_matrix(const InputWeights& r);

struct LqrDesign {
  double design_load_N = 0;
  Gain K = Gain::Zero();  // [4 x 12]: u = -K x
  CareResult care;        // status, residual, conditioning, closed-loop poles of the design
  bool ok() const { return care.status == CareStatus::ok; }
};

// Designs the gain at axial load F on the reduced model. A non-ok CARE is returned as is
// (status + message); the gain is then zero and must not be used.
LqrDesign design_lqr(const ReducedModel& reduced, double axial_load_N,
                     const ControllerParameters& parameters);

}  // namespace buckle::control
