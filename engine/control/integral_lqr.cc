#include "engine/control/integral_lqr.h"

#include "engine/control/plane_care.h"

namespace buckle::control {

AugmentedSystem augment(const ReducedModel& reduced, double F) {
  AugmentedSystem s;
  s.A.setZero();
  s.A.topLeftCorner<8, 8>() = reduced.A(F);
  s.A.block<4, 4>(8, 0).setIdentity();  // dx_i/dt = q_m (eq. 18)
  s.B.setZero();
  s.B.topRows<8>() = reduced.B();
  return s;
}

Matrix12 state_weight_matrix(const StateWeights& q) {
  Eigen::Matrix<double, 12, 1> d;
  d << q.q1_y, q.q1_z, q.q2_y, q.q2_z,                  //
      q.q1_dot_y, q.q1_dot_z, q.q2_dot_y, q.q2_dot_z,  //
      q.integral_q1_y, q.integral_q1_z, q.integral_q2_y, q.integral_q2_z;
  return d.asDiagonal();
}

Matrix4 input_weight_matrix(const InputWeights& r) {
  return Eigen::Vector4d(r.r_1, r.r_2, r.r_3, r.r_4).asDiagonal();
}

LqrDesign design_lqr(const ReducedModel& reduced, double F, const ControllerParameters& p) {
  LqrDesign d;
  d.design_load_N = F;
  const AugmentedSystem s = augment(reduced, F);
  const Matrix12 Q = state_weight_matrix(p.q);
  const Matrix4 R = input_weight_matrix(p.r);
  if (p.kind == ControllerKind::lqr) {
    d.care = solve_care_by_plane(s.A.topLeftCorner<8, 8>(), s.B.topRows<8>(), Q.topLeftCorner<8, 8>(), R);
    if (d.ok()) d.K.leftCols<8>() = d.care.K;
  } else {
    d.care = solve_care_by_plane(s.A, s.B, Q, R);
    if (d.ok()) d.K = d.care.K;
  }
  return d;
}

}  // namespace buckle::control
