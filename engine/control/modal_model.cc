#include "engine/control/modal_model.h"

#include <cmath>
#include <numbers>

#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"

namespace buckle::control {

ModalBasis compute_modal_basis(const DesignPlant& plant, double F_b) {
  if (!(F_b < plant.F_cr_N))
    throw InvalidParameter("controller.modal_basis.load_N", format_value(F_b),
                           "the basis load must be below the design model's F_cr = " +
                               format_value(plant.F_cr_N) + " N");
  ModalBasis b;
  b.load_N = F_b;
  const model::FeModel& fe = plant.fe;
  b.Phi = Eigen::MatrixXd::Zero(fe.dofs, 4);
  const double l_b = fe.parameters.beam_length_m;
  for (int p = 0; p < 2; ++p) {
    const model::PlaneModel& plane = plant.planes[p];
    model::PlaneModes modes = model::plane_modes(plane, 2, F_b);
    for (int j = 0; j < 2; ++j) {
      // Sign: lateral DOFs on the beam correlate positively with sin((j+1) pi x / l_b).
      double correlation = 0;
      for (int node = 1; node <= fe.nodes - 2; ++node)
        correlation += modes.shapes(2 * node, j) *
                       std::sin((j + 1) * std::numbers::pi * fe.node_x_m[node] / l_b);
      if (correlation < 0) modes.shapes.col(j) *= -1.0;
      const int col = modal_index(j, plane.plane);
      for (int k = 0; k < static_cast<int>(plane.dofs.size()); ++k)
        b.Phi(plane.dofs[k], col) = plane.sign[k] * modes.shapes(k, j);
    }
    b.plane_shapes[p] = modes.shapes;
  }
  return b;
}

ReducedModel reduce(const DesignPlant& plant, const ModalBasis& basis) {
  ReducedModel r;
  r.basis_load_N = basis.load_N;
  r.K_e.setZero();
  r.K_g.setZero();
  r.D.setZero();
  r.B_force.setZero();
  r.C_strain.setZero();
  r.F_cr_reduced_N = INFINITY;
  // Per plane (the planes are uncoupled, so the cross-plane blocks are exactly zero).
  for (int p = 0; p < 2; ++p) {
    const model::PlaneModel& plane = plant.planes[p];
    const Eigen::MatrixXd& S = basis.plane_shapes[p];  // [2N x 2]
    const Eigen::Matrix2d Ke = S.transpose() * (plane.K_e * S);
    const Eigen::Matrix2d Kg = S.transpose() * (plane.K_g * S);
    const Eigen::Matrix2d D = S.transpose() * plant.damping[p] * S;
    const Eigen::Matrix2d B = S.transpose() * plane.B;  // cols: support A, support B
    const Eigen::Matrix2d C = plane.C * S;              // rows: gauge 1, gauge 2
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const int qi = 2 * i + p, qj = 2 * j + p;
        r.K_e(qi, qj) = 0.5 * (Ke(i, j) + Ke(j, i));
        r.K_g(qi, qj) = 0.5 * (Kg(i, j) + Kg(j, i));
        r.D(qi, qj) = 0.5 * (D(i, j) + D(j, i));
        r.B_force(qi, p + 2 * j) = B(i, j);   // u = [F_y,A, F_z,A, F_y,B, F_z,B]
        r.C_strain(2 * i + p, qj) = C(i, j);  // y = [eps_y1, eps_z1, eps_y2, eps_z2]
      }
    // F_cr of this plane's 2-mode model: lowest positive lambda of Ke x = lambda Kg x.
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (Kg + Kg.transpose()),
                                                                 0.5 * (Ke + Ke.transpose()));
    const double mu = es.eigenvalues().maxCoeff();  // mu = 1 / lambda
    if (mu > 0) r.F_cr_reduced_N = std::min(r.F_cr_reduced_N, 1.0 / mu);
  }
  return r;
}

Matrix8 ReducedModel::A(double F) const {
  Matrix8 A = Matrix8::Zero();
  A.topRightCorner<4, 4>().setIdentity();
  A.bottomLeftCorner<4, 4>() = -(K_e - F * K_g);
  A.bottomRightCorner<4, 4>() = -D;
  return A;
}

Matrix84 ReducedModel::B() const {
  Matrix84 B = Matrix84::Zero();
  B.bottomRows<4>() = B_force;
  return B;
}

Matrix48 ReducedModel::C() const {
  Matrix48 C = Matrix48::Zero();
  C.leftCols<4>() = C_strain;
  return C;
}

}  // namespace buckle::control
