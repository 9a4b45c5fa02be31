#include "engine/simulate/planar_plant.h"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/control/anti_aliasing_filter.h"
#include "engine/numerics/input_delay.h"
#include "engine/numerics/sparse_eigen.h"
#include "engine/numerics/numerical_failure.h"

extern "C" void dgebal_(const char* job, const int* n, double* A, const int* lda, int* ilo, int* ihi,
                        double* scale, int* info);

namespace buckle::simulate {

PlanarPlant build_planar_plant(const model::StructuralModel& truth, model::Plane plane_id,
                               double f_a, int filter_order, double filter_cutoff_Hz) {
  const int p = static_cast<int>(plane_id);
  const model::PlaneModel& plane = truth.planes[p];
  PlanarPlant s;
  const int n = static_cast<int>(plane.M.rows());
  s.dofs = n;
  s.actuator_bandwidth_Hz = f_a;
  const bool lag = f_a > 0;
  s.filter_order = std::max(0, filter_order);
  s.filter_cutoff_Hz = s.filter_order > 0 ? filter_cutoff_Hz : 0.0;
  s.filter_offset = 2 * n + (lag ? 2 : 0);
  s.states = s.filter_offset + 2 * s.filter_order;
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

  s.C_out = Eigen::MatrixXd::Zero(PlanarPlant::kOutputs, s.states);
  if (s.filter_order > 0) {
    // Each gauge's filter: dx_f/dt = A_f x_f + B_f (C_0 r)_g, the strain output C_f x_f.
    const control::StateSpace f = control::butterworth_lowpass(s.filter_order, s.filter_cutoff_Hz);
    const int q = s.filter_order;
    const Eigen::MatrixXd Cr(plane.C);
    for (int g = 0; g < 2; ++g) {
      const int at = s.filter_offset + g * q;
      s.A0.block(at, at, q, q) = f.A;
      s.A0.block(at, 0, q, n) = f.B * Cr.row(g);
      s.C_out.block(g, at, 1, q) = f.C;
    }
  } else {
    s.C_out.block(0, 0, 2, n) = plane.C;
  }
  s.C_out(2, plane.central_lateral) = 1.0;
  // The extension ends' displacements conjugate to the support forces (B^T r): the stacks' stroke.
  s.C_out.block(3, 0, 2, n) = plane.B.transpose();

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
  if (filter_order > 0) {
    // The filters at rest under the constant strain: A_f x_f + B_f y = 0, by the filter rows
    // of A(0) (in physical units: undo the balancing on those rows and columns).
    const int q = filter_order;
    for (int g = 0; g < 2; ++g) {
      const int at = filter_offset + g * q;
      const Eigen::MatrixXd Af = Eigen::MatrixXd(
          scale.segment(at, q).asDiagonal() * A0.block(at, at, q, q) * scale.segment(at, q).cwiseInverse().asDiagonal());
      const Eigen::VectorXd drive =
          scale.segment(at, q).asDiagonal() * (A0.block(at, 0, q, dofs) * scale.head(dofs).cwiseInverse().asDiagonal() * x.head(dofs));
      x.segment(at, q) = Af.partialPivLu().solve(-drive);
    }
  }
  return x.cwiseQuotient(scale);
}

int PlanarPlant::discrete_states() const { return states + 2 * numerics::delay_buffers(delay_samples); }

Eigen::MatrixXd PlanarPlant::discrete_outputs() const {
  return numerics::delayed_outputs(C_out.topRows(outputs), 2, delay_samples);
}

Eigen::VectorXd PlanarPlant::discrete_static_state(double F, double f_imp) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(discrete_states());
  x.head(states) = static_state(F, f_imp);
  return x;
}

DiscretePlant discretize_exact(const PlanarPlant& plant, double F, double T) {
  const Eigen::MatrixXd A = plant.system_matrix(F);
  DiscretePlant d = zero_order_hold(A, plant.B, T);
  if (numerics::delay_buffers(plant.delay_samples) == 0) return d;
  const double f = numerics::delay_fraction(plant.delay_samples);
  const Eigen::MatrixXd late = f > 0 ? zero_order_hold(A, plant.B, (1.0 - f) * T).G : Eigen::MatrixXd();
  numerics::DelayedHold h = numerics::delay_inputs(d.E, d.G, late, 2, plant.delay_samples);
  return {std::move(h.E), std::move(h.G)};
}

}  // namespace buckle::simulate
