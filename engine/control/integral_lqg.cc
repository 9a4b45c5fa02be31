#include "engine/control/integral_lqg.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>

#include "engine/control/anti_aliasing_filter.h"
#include "engine/control/design_failure.h"
#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"
#include "engine/numerics/dense_eigenvalues.h"
#include "engine/numerics/input_delay.h"
#include "engine/numerics/zoh_exponential.h"

namespace buckle::control {
namespace {

// The k lowest modes of the plane at F_b, signed by correlation with sin(j pi x / l_b).
Eigen::MatrixXd signed_modes(const DesignPlant& plant, int p, int k, double F_b) {
  const model::FeModel& fe = plant.fe;
  const model::PlaneModel& plane = plant.planes[p];
  const int dofs = static_cast<int>(plane.dofs.size());
  if (k > dofs - 2)
    throw InvalidParameter("controller.lqg.modes", std::to_string(k),
                           "the design model's plane has " + std::to_string(dofs) +
                               " degrees of freedom, at most " + std::to_string(dofs - 2) +
                               " modes can be taken (raise model.nodes)");
  model::PlaneModes modes = model::plane_modes(plane, k, F_b);
  const double l_b = fe.parameters.beam_length_m;
  for (int j = 0; j < k; ++j) {
    double correlation = 0;
    for (int node = 1; node <= fe.nodes - 2; ++node)
      correlation += modes.shapes(2 * node, j) * std::sin((j + 1) * std::numbers::pi * fe.node_x_m[node] / l_b);
    if (correlation < 0) modes.shapes.col(j) *= -1.0;
  }
  return modes.shapes;
}

Eigen::MatrixXd sym(const Eigen::MatrixXd& X) { return 0.5 * (X + X.transpose()); }

}  // namespace

LqgPlaneReport lqg_design_model(const DesignPlant& plant, int p, const ControllerParameters& c, double F, double F_b) {
  const int k = c.lqg.modes;
  const model::PlaneModel& plane = plant.planes[p];
  const Eigen::MatrixXd S = signed_modes(plant, p, k, F_b);
  const Eigen::MatrixXd Ke = sym(S.transpose() * (plane.K_e * S));
  const Eigen::MatrixXd Kg = sym(S.transpose() * (plane.K_g * S));
  const Eigen::MatrixXd Dm = sym(S.transpose() * plant.damping[p] * S);
  const Eigen::MatrixXd Bm = S.transpose() * plane.B;  // [k x 2]
  const Eigen::MatrixXd Cm = plane.C * S;              // [2 x k]
  const Eigen::MatrixXd KF = Ke - F * Kg;

  LqgPlaneReport r;
  r.modes = k;
  // Static correction: exact DC gain C_0 (K_e - F K_g)^-1 B_0 less the modes' share.
  const Eigen::MatrixXd K_full = Eigen::MatrixXd(plane.K_e) - F * Eigen::MatrixXd(plane.K_g);
  const Eigen::FullPivLU<Eigen::MatrixXd> full(K_full), reduced(KF);
  if (!full.isInvertible() || !reduced.isInvertible())
    throw DesignFailure("integral_lqg: the design load " + std::to_string(F) +
                        " N is a buckling load of the design model (K_e - F K_g singular)");
  r.static_correction = plane.C * full.solve(plane.B) - Cm * reduced.solve(Bm);

  const bool lag = c.actuator.bandwidth_Hz > 0;
  const int n_aa = c.sensor.has_anti_aliasing() ? c.sensor.anti_aliasing_order : 0;
  const int n = 2 * k + (lag ? 2 : 0) + 2 * n_aa;
  const int at_lag = 2 * k, at_filter = 2 * k + (lag ? 2 : 0);
  // Continuous model: inputs [u (2) | w (k)], strain s = Cs x + Ds u.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 2 + k);
  A.block(0, k, k, k).setIdentity();
  A.block(k, 0, k, k) = -KF;
  A.block(k, k, k, k) = -Dm;
  B.block(k, 2, k, k).setIdentity();
  Eigen::MatrixXd Cs = Eigen::MatrixXd::Zero(2, n), Ds = Eigen::Matrix2d::Zero();
  Cs.leftCols(k) = Cm;
  if (lag) {
    const double wa = 2.0 * std::numbers::pi * c.actuator.bandwidth_Hz;
    A.block(k, at_lag, k, 2) = Bm;
    A.block(at_lag, at_lag, 2, 2) = -wa * Eigen::Matrix2d::Identity();
    B.block(at_lag, 0, 2, 2) = wa * Eigen::Matrix2d::Identity();
    Cs.block(0, at_lag, 2, 2) = r.static_correction;
  } else {
    B.block(k, 0, k, 2) = Bm;
    Ds = r.static_correction;
  }
  Eigen::MatrixXd Cy = Cs, Dy = Ds;
  if (n_aa > 0) {
    const StateSpace f = butterworth_lowpass(n_aa, c.sensor.anti_aliasing_cutoff_Hz);
    Cy = Eigen::MatrixXd::Zero(2, n);
    Dy = Eigen::Matrix2d::Zero();
    for (int g = 0; g < 2; ++g) {
      const int at = at_filter + g * n_aa;
      A.block(at, at, n_aa, n_aa) = f.A;
      A.block(at, 0, n_aa, n) += f.B * Cs.row(g);
      B.block(at, 0, n_aa, 2) += f.B * Ds.row(g);
      Cy.block(g, at, 1, n_aa) = f.C;
    }
  }

  // Exact ZOH and the delay buffers.
  const double T = 1.0 / c.sample_rate_Hz, d = c.computation_delay_samples;
  const simulate::ZeroOrderHold zoh = simulate::zero_order_hold(A, B, T);
  Eigen::MatrixXd Phi = zoh.E, G = zoh.G, H = Cy;
  const int buffers = numerics::delay_buffers(d);
  const double fraction = numerics::delay_fraction(d);
  if (buffers > 0) {
    const Eigen::MatrixXd late = fraction > 0 ? simulate::zero_order_hold(A, B, (1.0 - fraction) * T).G : Eigen::MatrixXd();
    numerics::DelayedHold h = numerics::delay_inputs(zoh.E, zoh.G, late, 2, d);
    Phi = std::move(h.E);
    G = std::move(h.G);
    H = numerics::delayed_outputs(Cy, 2, d);
  }
  if (Dy.cwiseAbs().maxCoeff() > 0) {
    // y_k = C x_k + D_res u_(k-m-1): the command held just before kT.
    const int m = static_cast<int>(std::floor(d));
    int at = n + 2 * m;  // buffer p_(m+1)
    if (fraction == 0.0) {
      // One more buffer p_(b+1)+ = p_b (or u_k without a delay).
      const int N0 = static_cast<int>(Phi.rows());
      Eigen::MatrixXd Phi2 = Eigen::MatrixXd::Zero(N0 + 2, N0 + 2), G2 = Eigen::MatrixXd::Zero(N0 + 2, G.cols());
      Phi2.topLeftCorner(N0, N0) = Phi;
      G2.topRows(N0) = G;
      if (buffers == 0)
        G2.block(N0, 0, 2, 2).setIdentity();
      else
        Phi2.block(N0, N0 - 2, 2, 2).setIdentity();
      Eigen::MatrixXd H2 = Eigen::MatrixXd::Zero(2, N0 + 2);
      H2.leftCols(N0) = H;
      Phi = std::move(Phi2);
      G = std::move(G2);
      H = std::move(H2);
      at = N0;
    }
    H.block(0, at, 2, 2) += Dy;
  }
  r.model_states = static_cast<int>(Phi.rows());
  r.Phi = Phi;
  r.Gamma = G.leftCols(2);
  r.Gamma_w = G.rightCols(k);
  r.H = H;

  // The mode-1 row of the 2-mode modal filter (C_0 [phi_1 phi_2])^-1.
  const Eigen::Matrix2d C2 = Cm.leftCols(2);
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(C2);
  if (!(svd.singularValues()(1) > 1e-8 * svd.singularValues()(0)))
    throw DesignFailure(
        "the strain gauges cannot tell the first two modes apart (C_0 Phi singular); move "
        "model.gauge_1_position_m / gauge_2_position_m off the nodes of mode 2");
  r.integral_row = C2.inverse().row(0);
  return r;
}

namespace {

LinearBlock law_block(const LqgPlaneReport& r, double T) {
  const int nz = r.model_states;
  const Eigen::MatrixXd Kz = r.K.leftCols(nz);
  const Eigen::Vector2d Ki = r.K.col(nz);
  const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(nz, nz) - r.L * r.H;
  const Eigen::MatrixXd F = r.Phi - r.Gamma * Kz;
  LinearBlock b;
  b.A = Eigen::MatrixXd::Zero(nz + 1, nz + 1);
  b.A.topLeftCorner(nz, nz) = F * N;
  b.A.topRightCorner(nz, 1) = -r.Gamma * Ki;
  b.A(nz, nz) = 1.0;
  b.B.resize(nz + 1, 2);
  b.B.topRows(nz) = F * r.L;
  b.B.row(nz) = T * r.integral_row;
  b.C.resize(2, nz + 1);
  b.C.leftCols(nz) = -Kz * N;
  b.C.col(nz) = -Ki;
  b.D = -Kz * r.L;
  // Start: the estimator's steady state for y0 with zero commands, the integrator at rest.
  b.S = Eigen::MatrixXd::Zero(nz + 1, 2);
  b.S.topRows(nz) = (Eigen::MatrixXd::Identity(nz, nz) - r.Phi * N).partialPivLu().solve(r.Phi * r.L);
  b.s = Eigen::VectorXd::Ones(nz + 1);
  return b;
}

std::string dare_failure(const char* what, int p, double F, const numerics::DareResult& d) {
  std::ostringstream m;
  m << "integral_lqg " << what << " at F = " << F << " N, " << (p == 0 ? "y" : "z") << " plane: "
    << numerics::to_string(d.status) << " (" << d.message << ")";
  return m.str();
}

}  // namespace

void design_lqg_point(SchedulePoint& s, const DesignPlant& plant, const ControllerParameters& c) {
  const double F = s.load_N;
  const double F_b = s.reduced.basis_load_N;  // basis_load_for(controller.modal_basis, F) (controller_kinds.h)
  const double T = 1.0 / c.sample_rate_Hz;
  const LqgParameters& g = c.lqg;
  LqgReport report;
  LinearController law;
  law.domain = TimeDomain::discrete;
  law.load_N = F;
  for (int p = 0; p < 2; ++p) {
    LqgPlaneReport r = lqg_design_model(plant, p, c, F, F_b);
    const int k = r.modes, nz = r.model_states;
    // LQR on [z; x_i].
    Eigen::MatrixXd Pa = Eigen::MatrixXd::Zero(nz + 1, nz + 1), Ga = Eigen::MatrixXd::Zero(nz + 1, 2);
    Pa.topLeftCorner(nz, nz) = r.Phi;
    Pa.block(nz, 0, 1, nz) = T * r.integral_row * r.H;
    Pa(nz, nz) = 1.0;
    Ga.topRows(nz) = r.Gamma;
    r.Q = Eigen::MatrixXd::Zero(nz + 1, nz + 1);
    for (int j = 0; j < k; ++j) {
      r.Q(j, j) = j == 0 ? g.q1 : g.q_higher;
      r.Q(k + j, k + j) = j == 0 ? g.q1_dot : g.q_higher_dot;
    }
    r.Q(nz, nz) = g.integral_q1;
    r.R = Eigen::Vector2d(p == 0 ? c.r.r_1 : c.r.r_2, p == 0 ? c.r.r_3 : c.r.r_4).asDiagonal();
    r.lqr = numerics::solve_dare(Pa, Ga, r.Q, r.R);
    r.Phi_aug = Pa;
    r.Gamma_aug = Ga;
    if (r.lqr.status != numerics::DareStatus::ok) throw DesignFailure(dare_failure("LQR", p, F, r.lqr));
    r.K = r.lqr.K;
    // Kalman filter (the dual DARE): prior covariance X, L = X H^T (H X H^T + V)^-1.
    r.W = g.process_noise_std * g.process_noise_std * Eigen::MatrixXd::Identity(k, k);
    r.V = g.measurement_noise_std * g.measurement_noise_std * Eigen::MatrixXd::Identity(2, 2);
    const Eigen::MatrixXd Wz = r.Gamma_w * r.W * r.Gamma_w.transpose();
    r.kalman = numerics::solve_dare(r.Phi.transpose(), r.H.transpose(), 0.5 * (Wz + Wz.transpose()), r.V);
    if (r.kalman.status != numerics::DareStatus::ok) throw DesignFailure(dare_failure("Kalman filter", p, F, r.kalman));
    const Eigen::MatrixXd& X = r.kalman.X;
    r.L = (r.H * X * r.H.transpose() + r.V).ldlt().solve(r.H * X).transpose();

    PlaneLaw plane_law;
    plane_law.blocks.push_back(law_block(r, T));
    // The design loop: z+ = Phi z + Gamma u, y = H z, closed by the law.
    const LinearBlock& b = plane_law.blocks.front();
    const int nc = nz + 1;
    Eigen::MatrixXd Lp(nz + nc, nz + nc);
    Lp << r.Phi + r.Gamma * b.D * r.H, r.Gamma * b.C, b.B * r.H, b.A;
    r.loop_poles = simulate::dense_eigenvalues(Lp);  // balanced: the states span 1e-6 (q) to 1e2 (N)
    r.loop_spectral_radius = r.loop_poles.cwiseAbs().maxCoeff();
    if (!(r.loop_spectral_radius < 1.0))
      throw DesignFailure("integral_lqg at F = " + std::to_string(F) + " N: the design model closed by the law is " +
                          "not stable (spectral radius " + std::to_string(r.loop_spectral_radius) + ")");
    law.planes[p] = std::move(plane_law);
    report.planes[p] = std::move(r);
  }
  s.discrete = std::move(law);
  s.continuous = LinearController{};
  s.continuous.domain = TimeDomain::continuous;
  s.has_continuous = false;
  s.lqg = std::move(report);
}

}  // namespace buckle::control
