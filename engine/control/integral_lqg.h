#pragma once
// Observer-based integral LQG (controller.kind = "integral_lqg", [controller.lqg]): per plane a
// discrete Kalman filter in current-estimator form on a k-mode design model that carries the
// loop's hardware, a discrete LQR on that model plus one integrator, designed at each load of
// the schedule.
//
// Design model of plane p at design load F (basis load F_b = controller.modal_basis):
//   modes      S = the k lowest modes of (K_e - F_b K_g, M) of the plane [2N x k], mass-normalised,
//              mode j signed so that its lateral displacements correlate positively with
//              sin(j pi x / l_b) (modal_model.h's convention, extended to k modes)
//   structure  q'' = -(K~_e - F K~_g) q - D~ q' + B~ f,   s = C~ q + D_res f
//              K~ = S^T K S, D~ = S^T D S, B~ = S^T B_0 [k x 2], C~ = C_0 S [2 x k]
//   static correction of the truncated modes (residual flexibility, exact DC gain):
//              D_res = C_0 (K_e - F K_g)^-1 B_0 - C~ (K~_e - F K~_g)^-1 B~     [strain / N, 2 x 2]
//   actuator   f = a, a' = omega_a (u - a)   (controller.actuator.bandwidth_Hz > 0), else f = u
//   sensor     y = Butterworth low-pass of s per gauge (controller.sensor, anti_aliasing_filter.h),
//              else y = s
//   sampling   exact ZOH at T = 1 / sample_rate_Hz (zero_order_hold), the computation delay as
//              numerics/input_delay.h's buffer states (the model's commands u are delayed, the
//              process noise w, modal forces [N / sqrt(kg)] on q'', is not).
//   Where s has a feedthrough (no actuator lag, no filter: y = C~ q + D_res u(t)), the sample
//   y_k sees the command held just before kT (the quasi-static response has no time to follow
//   a switch at kT): u_(k-m-1) for a delay m + f, one more buffer state when f = 0.
// State z = [q (k) | q' (k) | a (2, with lag) | filter (2 n_aa: gauge 1's, then gauge 2's) |
// delayed commands (2 per buffer)] in q [sqrt(kg) m], q' [sqrt(kg) m/s], a [N], filter
// [strain], buffers [N]; n_z = its size.
//
// Integral action: x_i+ = x_i + T m^T y_k with m^T the mode-1 row of the paper's 2-mode modal
// filter (C_0 [phi_1 phi_2])^-1 (eq. 26), i.e. the integral of the *measured* modal coordinate
// q_1 [sqrt(kg) m s] (eq. 16 for q_1). Not the estimate: the design model has no constant
// imperfection force, so at rest the estimate is biased and an integral of it would zero a
// biased quantity; the measured combination of the gauges is driven to zero exactly.
//
// LQR: the DARE (numerics/dare.h) of the augmented [z; x_i], cost sum_k x^T Q x + u^T R u with
// Q = diag(q1 on q_1, q_higher on q_2..q_k, q1_dot on q_1', q_higher_dot on q_2'..q_k', 0 on
// the hardware states, integral_q1 on x_i), R = diag(r of the plane's two supports,
// controller.r); u = -K [z; x_i] = -[K_z K_i] [z; x_i].
// Kalman filter: the dual DARE (Phi^T, H^T, Gamma_w W Gamma_w^T, V), W = process_noise_std^2 I_k,
// V = measurement_noise_std^2 I_2; prior covariance P, gain L = P H^T (H P H^T + V)^-1.
//
// The law (linear_controller.h), one block per plane, state [zbar (n_z) | x_i (1)], zbar the
// predicted (prior) estimate; with N = I - L H:
//   zhat_k = N zbar_k + L y_k,  u_k = -K_z zhat_k - K_i x_i,k,
//   zbar_k+1 = Phi zhat_k + Gamma u_k,   x_i,k+1 = x_i,k + T m^T y_k
//   A_c = [(Phi - Gamma K_z) N, -Gamma K_i; 0, 1],  B_c = [(Phi - Gamma K_z) L; T m^T],
//   C_c = [-K_z N, -K_i],  D_c = -K_z L.
// Start state for a constant y0 (the beam at rest, no command before): the estimator's own
// steady state with the commands it knows to be zero, zbar0 = (I - Phi N)^-1 Phi L y0, and the
// integrator at rest (S = [(I - Phi N)^-1 Phi L; 0], s = 1), so the estimate starts at the
// deflected beam instead of kicking towards it. Every load's law has the same state order
// (k, the hardware and the delay do not depend on F), so the schedule interpolates them.
// There is no continuous analysis form (the delay and the hold are part of the design):
// SchedulePoint::has_continuous is false and the continuous-domain analysis refuses the kind.

#include "engine/control/controller_parameters.h"
#include "engine/control/modal_model.h"
#include "engine/control/schedule_point.h"

namespace buckle::control {

// The kind's design at point.load_N on the basis load point.reduced.basis_load_N
// (controller_kinds.h sets both): fills point.lqg, point.discrete.
// Throws InvalidParameter (controller.lqg.modes beyond what the plane's model has) or
// DesignFailure (a DARE without a stabilising solution, a singular 2-mode modal filter).
void design_lqg_point(SchedulePoint& point, const DesignPlant& plant, const ControllerParameters& parameters);

// The discrete design model of one plane (above), without the integrator: for tests and reports.
LqgPlaneReport lqg_design_model(const DesignPlant& plant, int plane, const ControllerParameters& parameters,
                                double load_N, double basis_load_N);

}  // namespace buckle::control
