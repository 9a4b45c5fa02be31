#pragma once
// The controller as a value: per plane, the linear law from the plane's two gauge strains to
// its two commanded support forces, at one frozen schedule load, as a series of linear blocks
// (in the spirit of Drake's LinearSystem and Diagram):
//
//   block j:  x_j+ = A_j x_j + B_j in_j,   out_j = C_j x_j + D_j in_j       (discrete, period T)
//             dx_j/dt = A_j x_j + B_j in_j, out_j = C_j x_j + D_j in_j      (continuous analysis form)
//   in_1 = y = [eps_gauge1, eps_gauge2] of the plane [-]   (strains at x_s1, x_s2; eq. 6)
//   in_j+1 = out_j,   u = out_last = [F_A, F_B] of the plane [N]   (support A, support B; eq. 4)
//   plane 0 = y (v, phi_z), plane 1 = z (w, phi_y)
//
// The law as one system (A_c, B_c, C_c, D_c) is `composed`, with the states of the blocks in
// series order; the kind's realisation names them and their units (e.g. lqr_controller.h). The
// time-domain loop steps the blocks one after the other (sampled_controller.h; a block that is
// a bank of first-order sections then costs and rounds like the sections themselves), the
// frozen-load analysis takes the composed system (simulate/stability.h).
//
// What the law leaves out is explicit: the nonlinear output stage (stack distribution and
// saturation, output_stage.h) follows it in the time domain; the frozen-load analysis uses the
// linear law alone and says so.
//
// Every law of one schedule has the same blocks and state sizes, and both planes' laws have the
// same block sizes, so that the controller's state carries over when the schedule switches, the
// planes are stepped side by side, and interpolating two laws block by block is the law of the
// interpolated design (gain_schedule.h).
//
// Start state: for an input in0 constant for all time (the beam at rest before the controller
// is switched on), block j starts at x0_j = (S_j in0_j) ./ s_j (elementwise), in0_j+1 the
// block's output there: a first-order section's steady state b in / (1 - a) (S = b, s = 1 - a),
// integrators and filters that start at rest (S = 0, s = 1).

#include <Eigen/Dense>
#include <array>
#include <vector>

namespace buckle::control {

enum class TimeDomain { discrete, continuous };

// x+ = A x + B in, out = C x + D in (or dx/dt = ...): [n x n], [n x m], [p x n], [p x m].
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  int states() const { return static_cast<int>(A.rows()); }
};

struct LinearBlock : StateSpace {
  Eigen::MatrixXd S;  // [n x m] start state numerator
  Eigen::VectorXd s;  // [n] its divisor
};

struct PlaneLaw {
  std::vector<LinearBlock> blocks;  // in series, the first takes y, the last gives u
  int states() const;
};

struct LinearController {
  TimeDomain domain = TimeDomain::discrete;
  double load_N = 0;                // the schedule load it is designed (or interpolated) for
  std::array<PlaneLaw, 2> planes;   // y, z
};

// The blocks in series as one system: x = [x_1; x_2; ...],
//   A = [A_1 0; B_2 C_1 A_2],  B = [B_1; B_2 D_1],  C = [D_2 C_1  C_2],  D = D_2 D_1   (two blocks).
StateSpace composed(const PlaneLaw& law);

// x0 of every block for the constant input in0 (see above), stacked in series order.
Eigen::VectorXd start_state(const PlaneLaw& law, const Eigen::VectorXd& in0);

// True if both planes' laws are the same matrices bit for bit (then one plane's analysis
// stands for both on a symmetric truth model).
bool planes_identical(const LinearController& c);

// Block by block: a block whose matrices are the same in a and b stays as it is, any other
// block is (1 - w) a + w b entry by entry; the load likewise. a and b must have the same domain
// and block sizes (std::invalid_argument otherwise).
LinearController interpolate(const LinearController& a, const LinearController& b, double w);

// Bitwise equality of every matrix (and the domain); the load is not compared.
bool same_law(const LinearController& a, const LinearController& b);

// Bitwise equality of two blocks' matrices (the test `interpolate` uses to keep a block).
bool same_block(const LinearBlock& a, const LinearBlock& b);

}  // namespace buckle::control
