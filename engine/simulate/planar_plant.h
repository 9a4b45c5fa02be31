#pragma once
// Continuous state space of one bending plane of the full FE truth model (eq. 7 and 8
// restricted to a plane; the planes are uncoupled, fe_model.h), with all 2N DOFs kept.
//
//   d/dt [r; dr/dt] = [0 I; -M^-1 (K_e - F_x K_g)  -M^-1 D] [r; dr/dt] + [0; M^-1 b_u] f
//
// Scaled coordinates: x = S^-1 [r; dr/dt; a] with a diagonal S of powers of two, found by
// (1) carrying the velocities as dr/dt / omega_s, omega_s the highest natural frequency
// (MHz range here), then (2) LAPACK dgebal balancing (scaling only) of A(0). Unscaled, ||A T||_1
// is ~1e12 for Table 1 and scaling-and-squaring loses all accuracy (observed: a discrete spectral
// radius of 1e145 for a stable plant); after (1) it is ~5e5, after (2) ~3e3, so the matrix
// exponential needs ~10 instead of ~43 squarings. Powers of two make the scaling exact.
//
// Actuator bandwidth (first-order stack lag, hardware): with f_a > 0 two states a = (a_A, a_B)
// [N] are appended, da/dt = omega_a (u - a), and the structure is driven by a instead of u.
// The lag is the same for all stacks, so it commutes with the stack mapping (actuators.h) and
// acts per plane and support.
//
// Anti-aliasing filter (controller.sensor, control/anti_aliasing_filter.h): with order n > 0,
// n states per gauge are appended after the actuator's, each gauge's strain C_0 r drives its own
// Butterworth low-pass, and the strain outputs are the filters' outputs (what the ADC samples).
// At rest the filters hold the strain itself (unit DC gain).
//
// Inputs: columns (u_A, u_B, f_imp) [N]: support forces at the extension ends (or their
// commands, with lag) and the imperfection force at the central node in this plane's direction.
// Outputs (rows of C_out, kOutputs): strain at gauge 1, strain at gauge 2 (filtered, if a
// filter is configured), lateral midspan displacement [m], and the lateral displacements of the
// extension ends A and B where the support forces act (B^T r) [m], from which the ramp takes
// the stacks' strokes.

#include <Eigen/Dense>

#include "engine/model/structural_model.h"
#include "engine/numerics/zoh_exponential.h"

namespace buckle::simulate {

struct PlanarPlant {
  static constexpr int kOutputs = 5;
  int dofs = 0;          // 2N
  int states = 0;        // 4N (+2 with actuator lag, + 2 n_aa with the anti-aliasing filter)
  double omega_scale = 1.0;
  Eigen::VectorXd scale; // [states] physical state = scale .* x (r [m, rad], dr/dt, a [N])
  double actuator_bandwidth_Hz = 0.0;
  int filter_order = 0;            // n_aa, 0 = no anti-aliasing filter
  double filter_cutoff_Hz = 0.0;
  int filter_offset = 0;           // first filter state (gauge 1's, then gauge 2's)
  // The computation delay in front of the hold (controller.computation_delay_samples,
  // numerics/input_delay.h): it acts on the sampled plant only, whose state appends the
  // delayed commands of both supports (2 per buffer) to the continuous state.
  double delay_samples = 0.0;
  // The sampled plant's outputs: the first 3 rows of C_out, or all kOutputs where the ramp
  // tracks the stacks' strokes (truth_plant.h, LoopHardware::strokes).
  int outputs = kOutputs - 2;
  Eigen::MatrixXd A0;    // [states x states] A(F) = A0 + F A1
  Eigen::MatrixXd A1;
  Eigen::MatrixXd B;     // [states x 3] inputs (u_A, u_B, f_imp)
  Eigen::MatrixXd C_out; // [3 x states]
  Eigen::MatrixXd M_inv; // [2N x 2N]
  model::SparseMatrix K_e, K_g;  // for static equilibria
  Eigen::VectorXd b_imp;         // [2N] unit imperfection force
  int central_lateral = 0;

  Eigen::MatrixXd system_matrix(double axial_load_N) const { return A0 + axial_load_N * A1; }
  // State of static equilibrium at load F under a constant imperfection force f_imp (u = 0).
  Eigen::VectorXd static_state(double axial_load_N, double imperfection_force_N) const;

  // The sampled plant's state: the continuous state, then the delayed commands.
  int discrete_states() const;
  // Its outputs [outputs x discrete_states()]: those rows of C_out, zero on the delayed commands.
  Eigen::MatrixXd discrete_outputs() const;
  // Its state of static equilibrium (static_state, no command before the start: zeros).
  Eigen::VectorXd discrete_static_state(double axial_load_N, double imperfection_force_N) const;
};

PlanarPlant build_planar_plant(const model::StructuralModel& truth, model::Plane plane,
                               double actuator_bandwidth_Hz, int filter_order = 0, double filter_cutoff_Hz = 0.0);

// Exact zero-order-hold discretisation over T at a frozen load: x[k+1] = E x[k] + G w[k],
// w = (u_A, u_B, f_imp) held constant over the interval; [E G] = top rows of
// expm([A B; 0 0] T) (Van Loan 1978), by zero_order_hold (numerics/zoh_exponential.h); E [n x n],
// G [n x 3] with n = discrete_states(). With a computation delay the commands (u_A, u_B) are
// delayed exactly (numerics/input_delay.h; a fractional delay costs a second exponential, over
// the part (1 - f) T of the period); f_imp is not delayed.
using DiscretePlant = ZeroOrderHold;
DiscretePlant discretize_exact(const PlanarPlant& plant, double axial_load_N, double T_s);

}  // namespace buckle::simulate
