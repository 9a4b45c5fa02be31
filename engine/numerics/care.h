#pragma once
// Continuous-time algebraic Riccati equation (CARE) of the LQR design, paper eq. (24):
//
//   A^T P + P A - P G P + Q = 0,     G = B R^-1 B^T,
//
// and the optimal state feedback of eq. (23), u = -K x with K = R^-1 B^T P.
//
// Sizes: A [n x n], B [n x m], Q [n x n] symmetric, R [m x m] symmetric positive definite,
// P [n x n] symmetric, K [m x n]; n >= 1, m >= 1. Units: whatever the state-space model uses
// (for the buckling controller x = [q_m; q_m'; x_i] in modal units, u in N); x^T P x is the
// optimal cost-to-go of eq. (21) (units of x^T Q x times s), K has units of u per unit of x.
// The solver is scale-aware (balancing), so states in physical units are fine.
//
// Method: Schur-vector method on the Hamiltonian H = [A, -G; -Q, -A^T] (Laub 1979) after a
// symplectic diagonal balancing (a change of state units x = D x'), with the stable invariant
// subspace from an ordered real Schur form (LAPACK dgees with a Re(lambda) < 0 selector),
// P = U21 U11^-1, then one Newton (Kleinman) refinement step when the residual is above
// rounding level. Details, thresholds and references: care.cc.
//
// The solver never throws for numerical reasons and never hands out an unchecked gain: P and
// K are filled only when status == ok, which guarantees that
//   * H has exactly n eigenvalues with Re < 0, each farther from the imaginary axis than
//     axis_factor times its own rounding uncertainty,
//   * U11 is invertible with rcond_1(U11) >= min_rcond,
//   * P and K are finite, relative_residual <= max_relative_residual, and
//   * every closed-loop pole eig(A - B K), computed afresh from K, has Re < 0.
// With any other status P and K are empty (0 x 0) and `message` says why in words; the
// diagnostic fields are filled as far as the solver got (NaN where it did not get there).
//
// If Q is positive semi-definite, (A, B) stabilisable and (Q, A) detectable, P is the unique
// stabilising solution and it is positive semi-definite. Q is not required to be PSD; the
// solution returned is then the stabilising one, if it exists.
//
// Thread safety: reentrant; the LAPACK workspace is thread_local (one per OpenMP thread), sized
// by one workspace query per thread and problem size.

#include <Eigen/Dense>
#include <limits>
#include <string>

namespace buckle::control {

enum class CareStatus {
  ok,
  not_stabilizable,  // eigenvalues of H on or too near the imaginary axis (an unstabilisable or
                     // undetectable mode on the axis), or an unstable mode that B cannot reach
  ill_conditioned,   // U11 singular or numerically so, residual too large, a closed-loop pole
                     // of the computed gain not in the open left half plane, or a LAPACK
                     // failure (QR not converged)
  invalid_input      // sizes, non-symmetric Q/R, R not positive definite, non-finite entries
};

const char* to_string(CareStatus status);

// Thresholds of the acceptance checks. The defaults are the ones documented and tested; they
// are not study parameters (a study that needs different ones has a modelling problem).
struct CareOptions {
  // Symplectic diagonal balancing of H before the Schur decomposition (care.cc). Off only to
  // demonstrate what it buys (tests).
  bool balance = true;
  // An eigenvalue lambda_j of the balanced H counts as "on the imaginary axis" (refused,
  // not_stabilizable) unless |Re lambda_j| > axis_factor * eps * ||H_bal||_F * kappa_j, with
  // kappa_j = 1 / s_j its condition number (LAPACK dtrsna): the Schur form is backward stable
  // with an error of a few eps ||H_bal||, which moves lambda_j by up to eps ||H_bal|| kappa_j
  // to first order. A fixed relative threshold cannot do this job: an undetectable undamped
  // mode gives a 2 x 2 Jordan block on the axis, which rounding splits off it by up to
  // ~sqrt(eps) ||H|| (observed 1e-10 .. 1e-9 ||H||, kappa ~ 1e7), while the paper-like
  // integral-LQR model of the tests has genuine closed-loop poles at 8e-8 ||H_bal|| (slow
  // integral action, kappa ~ 5e3). See care.cc.
  double axis_factor = 100.0;
  // ill_conditioned if the LAPACK-style 1-norm estimate rcond_1(U11) falls below this
  // (P then has fewer than ~4 correct digits).
  double min_rcond = 1e-12;
  // ill_conditioned if relative_residual (after the Newton step) exceeds this (sqrt(eps)); the
  // tests' problems give 1e-17 .. 2e-12 (the larger for single-input systems with P spanning
  // 7 orders of magnitude, where rounding in forming the residual itself sets the floor).
  double max_relative_residual = 1.5e-8;
  // One Newton (Kleinman) step refines the Schur solution when its relative residual exceeds
  // this; the step is kept only if it lowers the residual. Set to infinity to switch it off.
  double refine_above = 1e-13;
};

struct CareResult {
  CareStatus status = CareStatus::invalid_input;
  std::string message;  // empty when ok; otherwise the reason, for a user

  Eigen::MatrixXd P;  // [n x n] symmetric stabilising solution (exactly symmetric)
  Eigen::MatrixXd K;  // [m x n] K = R^-1 B^T P

  // ||A^T P + P A - P G P + Q||_F / (||Q||_F + 2 ||A^T P||_F + ||P G P||_F), in the caller's
  // (unbalanced) coordinates; 0 if the denominator is 0.
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  double schur_residual = std::numeric_limits<double>::quiet_NaN();  // the same, before Newton
  int newton_steps = 0;  // 0 or 1: whether the Newton refinement was applied (and kept)
  // 1 / rcond_1(U11): the LAPACK-style (Hager/Higham) estimate of the 1-norm condition number
  // of U11, the top block of the orthonormal basis [U11; U21] of the stable invariant subspace
  // of the balanced H. It bounds how much the last step P = U21 U11^-1 amplifies the error of
  // the subspace; for an orthonormal basis cond_2(U11) = sqrt((1 + p_max^2) / (1 + p_min^2))
  // with p the eigenvalues of the balanced P, so it grows like ||P_bal|| when P is large.
  double condition_estimate = std::numeric_limits<double>::quiet_NaN();
  // min |Re lambda| over the n stable eigenvalues of H, divided by ||H_bal||_F (the matrix the
  // Schur decomposition works on). Small values mean a nearly undetectable or nearly
  // unstabilisable mode: a closed-loop pole close to the imaginary axis.
  double stability_margin = std::numeric_limits<double>::quiet_NaN();
  // min over the stable eigenvalues with |Re lambda_j| < 1e-2 ||H_bal|| of
  // |Re lambda_j| / (eps ||H_bal||_F kappa_j): how many first-order rounding uncertainties the
  // eigenvalue nearest to the axis is away from it (must exceed CareOptions::axis_factor);
  // infinity if no eigenvalue is that close.
  double axis_clearance = std::numeric_limits<double>::quiet_NaN();
  // ||P - P^T||_F / ||P||_F of U21 U11^-1 before it was symmetrised: a cheap accuracy check.
  double asymmetry = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXcd closed_loop_poles;  // [n] eig(A - B K) (unsorted; empty unless computed)
};

// Solves eq. (24) and forms K of eq. (23). Never throws for numerical reasons (status instead);
// std::bad_alloc only.
CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A,
                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                      const Eigen::Ref<const Eigen::MatrixXd>& R,
                      const CareOptions& options = {});

// CareResult::relative_residual of a given P for the CARE (A, B, Q, R): R is taken as given
// (symmetric positive definite, not checked), Q symmetrised as solve_care does.
double care_relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                              const Eigen::Ref<const Eigen::MatrixXd>& R,
                              const Eigen::Ref<const Eigen::MatrixXd>& P);

}  // namespace buckle::control
