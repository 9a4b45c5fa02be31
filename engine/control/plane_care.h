#pragma once
// The buckling controller's CARE (eq. 24), solved plane by plane when it decouples.
//
// The reduced model of eq. (14) and the augmented system of eq. (19) act on the y and z planes
// separately. In the state order of eq. (11)/(17), [q1y q1z q2y q2z | rates | integrals], the y
// states are the even indices and the z states the odd ones; with diagonal Q and R (as
// state_weight_matrix / input_weight_matrix make them) and every input acting on one plane
// only, the 2n-state CARE is two independent n-state CAREs:
//
//   A = blkdiag(A_y, A_z), B = blkdiag(B_y, B_z), Q = blkdiag(Q_y, Q_z), R = blkdiag(R_y, R_z)
//   (after the plane permutation)  =>  P = blkdiag(P_y, P_z),  K = blkdiag(K_y, K_z),
//
// because the block-diagonal matrix of the two stabilising solutions solves the whole CARE and
// stabilises the whole (block-diagonal) closed loop, and the stabilising solution is unique.
// Exact, not an approximation: the decoupling is detected from exact zeros, never from small
// entries. It is also what makes the gain schedule fast: the Schur form of the Hamiltonian
// costs O((2n)^3), so two [12 x 12] Hamiltonians cost a quarter of one [24 x 24], and one when
// the planes' data are bit-identical (a symmetric beam with equal y/z weights: the z plane's
// solution is then the y plane's).
//
// Thread safety: as solve_care (reentrant).

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "engine/numerics/care.h"

namespace buckle::control {

// Indices (into the states and into the inputs) of each plane; plane 0 = y, 1 = z.
struct PlanePartition {
  std::vector<Eigen::Index> states[2];
  std::vector<Eigen::Index> inputs[2];
};

// The partition if the CARE data decouple: an even number of states (y = even, z = odd
// indices), every column of B non-zero in one plane's rows only, at least one input per
// plane, and A, Q, R without a single non-zero entry between the planes. std::nullopt
// otherwise (also for sizes that do not match: solve_care reports those).
std::optional<PlanePartition> plane_partition(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                              const Eigen::Ref<const Eigen::MatrixXd>& R);

// solve_care() on each plane if the problem decouples, else on the whole (the same result up to
// rounding; the same acceptance checks, each applied per plane). The combined CareResult:
//   P, K, closed_loop_poles   the planes' assembled (poles: y plane's first);
//   relative_residual         of the assembled P for the whole CARE (numerics/care.h definition);
//   schur_residual, condition_estimate, asymmetry, newton_steps: the larger of the planes';
//   stability_margin, axis_clearance: the smaller (each relative to its plane's ||H_bal||).
// A plane whose CARE fails makes the whole fail with that plane's status, its message prefixed
// by the plane ("y plane: ..."), P and K empty.
CareResult solve_care_by_plane(const Eigen::Ref<const Eigen::MatrixXd>& A,
                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                               const Eigen::Ref<const Eigen::MatrixXd>& Q,
                               const Eigen::Ref<const Eigen::MatrixXd>& R,
                               const CareOptions& options = {});

}  // namespace buckle::control
