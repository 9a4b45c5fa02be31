#include "engine/simulate/planar_plant.h"

#include <Eigen/CholmodSupport>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/numerics/sparse_eigen.h"
#include "engine/numerics/numerical_failure.h"

extern "C" void dgebal_(const char* job, const int* n, double* A, const int* lda, int* ilo, int* ihi,
                        double* scale, int* info);

namespace buckle::simulate {

PlanarPlant build_planar_plant(const model::StructuralModel& truth, model::Plane plane_id,
                               double f_a) {
  const int p = static_cast<int>(plane_id);
  const model::PlaneModel& plane = truth.planes[p];
  PlanarPlant s;
  const int n = static_cast<int>(plane.M.rows());
  s.dofs = n;
  s.actuator_bandwidth_Hz = f_a;
  const bool lag = f_a > 0;
  s.states = 2 * n + (lag ? 2 : 0);
  s.central_lateral = plane.central_lateral;
  s.K_e = plane.K_e;
  s.K_g = plane.K_g;
  s.b_imp = plane.b_imp;

  const Eigen::MatrixXd M(plane.M);
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) throw numerics::NumericalFailure("mass matrix not positive definite");
  s.M_inv = llt.solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd MiK = s.M_inv * Eigen::MatrixXd(plane.K_e);
  const Eigen::MatrixXd MiG = s.M_inv * Eigen::MatrixXd(plane.K_g);
  const Eigen::MatrixXd MiD = s.M_inv * truth.damping[p];
  s.omega_scale = std::sqrt(model::largest_generalized_eigenvalue(plane.K_e, plane.M));
  const double w = s.omega_scale;

  // x = [r; v / w]:  dr/dt = w (v/w);  d(v/w)/dt = -(M^-1 K / w) r - M^-1 D (v/w) + M^-1 B f / w
  s.A0 = Eigen::MatrixXd::Zero(s.states, s.states);
  s.A1 = Eigen::MatrixXd::Zero(s.states, s.states);
  s.A0.block(0, n, n, n) = w * Eigen::MatrixXd::Identity(n, n);
  s.A0.block(n, 0, n, n) = -MiK / w;
  s.A0.block(n, n, n, n) = -MiD;
  s.A1.block(n, 0, n, n) = MiG / w;
  const Eigen::MatrixXd MiB = s.M_inv * plane.B / w;  // [n x 2]
  s.B = Eigen::MatrixXd::Zero(s.states, 3);
  if (lag) {
    const double wa = 2.0 * std::numbers::pi * f_a;
    s.A0.block(n, 2 * n, n, 2) = MiB;  // structure driven by the actuator states
    s.A0.block(2 * n, 2 * n, 2, 2) = -wa * Eigen::Matrix2d::Identity();
    s.B.block(2 * n, 0, 2, 2) = wa * Eigen::Matrix2d::Identity();
  } else {
    s.B.block(n, 0, n, 2) = MiB;
  }
  s.B.block(n, 2, n, 1) = s.M_inv * plane.b_imp / w;

  s.C_out = Eigen::MatrixXd::Zero(3, s.states);
  s.C_out.block(0, 0, 2, n) = plane.C;
  s.C_out(2, plane.central_lateral) = 1.0;

  // Balance A(0) (dgebal, job 'S': diagonal powers of two, no permutation): x = D^-1 x_w.
  Eigen::MatrixXd work = s.A0;
  const int N = s.states;
  int ilo = 0, ihi = 0, info = 0;
  Eigen::VectorXd D(N);
  dgebal_("S", &N, work.data(), &N, &ilo, &ihi, D.data(), &info);
  if (info != 0) throw numerics::NumericalFailure("dgebal failed");
  const Eigen::VectorXd Dinv = D.cwiseInverse();
  s.A0 = Dinv.asDiagonal() * s.A0 * D.asDiagonal();
  s.A1 = Dinv.asDiagonal() * s.A1 * D.asDiagonal();
  s.B = Dinv.asDiagonal() * s.B;
  s.C_out = s.C_out * D.asDiagonal();
  s.scale = D;
  s.scale.segment(n, n) *= w;
  return s;
}

Eigen::VectorXd PlanarPlant::static_state(double F, double f_imp) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(states);
  if (f_imp == 0.0) return x;
  const model::SparseMatrix K = K_e - F * K_g;
  Eigen::CholmodSimplicialLDLT<model::SparseMatrix, Eigen::Lower> ldlt;
  ldlt.cholmod().print = 0;
  ldlt.compute(K);
  if (ldlt.info() != Eigen::Success)
    throw numerics::NumericalFailure("no static equilibrium at the start load");
  x.head(dofs) = ldlt.solve(Eigen::VectorXd(b_imp * f_imp));
  return x.cwiseQuotient(scale);
}

DiscretePlant discretize_exact(const PlanarPlant& plant, double F, double T) {
  return zero_order_hold(plant.system_matrix(F), plant.B, T);
}

}  // namespace buckle::simulate
