#pragma once
// Discrete-time algebraic Riccati equation (DARE) of a discrete LQR design or of a discrete
// Kalman filter (its dual):
//
//   X = A^T X A - A^T X B (R + B^T X B)^-1 B^T X A + Q,
//
// and the optimal state feedback u_k = -K x_k with K = (R + B^T X B)^-1 B^T X A, which
// minimises sum_k (x_k^T Q x_k + u_k^T R u_k). The Kalman filter of x+ = A x + w, y = C x + v
// (cov w = W, cov v = V) is the dual: X = the prior error covariance of the DARE (A^T, C^T, W, V).
//
// Sizes: A [n x n] (may be singular: delay states), B [n x m], Q [n x n] symmetric positive
// semi-definite, R [m x m] symmetric positive definite; X [n x n], K [m x n]; n, m >= 1.
//
// Method: the stable deflating subspace of the symplectic pencil (Pappas, Laub & Sandell 1980)
//
//   L - lambda M,   L = [A 0; -Q I],   M = [I G; 0 A^T],   G = B R^-1 B^T,
//
// whose eigenvalues are those of the closed loop A - B K (|lambda| < 1) and their reciprocals;
// the pencil needs no inverse of A, so a singular A (eigenvalues 0 of the delay buffers; their
// reciprocals are infinite, beta = 0) is fine. LAPACK dggbal (scaling only) balances the pencil,
// dgges gives its generalised real Schur form ordered with |alpha / beta| < 1 first, and from
// the first n right Schur vectors [U1; U2] (back-scaled) X = U2 U1^-1, symmetrised.
// Where the QZ cannot separate the eigenvalues (closed-loop eigenvalues within ~1e-6 of the
// unit circle: lightly damped modes that Q does not weight, as in integral_lqg's design models,
// make the count of inside eigenvalues wrong or U1 singular), structured doubling (Chu, Fan &
// Lin 2005) solves the same equation instead (DareResult::doubling).
// Accepted (status ok) only if exactly n eigenvalues are inside the unit circle, U1 is
// invertible, X is finite, the relative residual (below) is <= max_relative_residual and
// every eigenvalue of A - B K, computed afresh, has modulus < 1. Where the Schur solution's
// residual is above refine_above, up to two Newton (Hewer 1971) steps refine it, each solving
// the Stein equation X+ = A_k^T X+ A_k + Q + K^T R K of its gain (kept if the residual drops). Otherwise X and K are empty
// and `message` says why.
//
// Thread safety: reentrant (the LAPACK workspaces are local).

#include <Eigen/Dense>
#include <limits>
#include <string>

namespace buckle::numerics {

enum class DareStatus { ok, no_stable_solution, ill_conditioned, invalid_input };

const char* to_string(DareStatus status);

struct DareResult {
  DareStatus status = DareStatus::invalid_input;
  std::string message;          // empty when ok
  Eigen::MatrixXd X;            // [n x n] stabilising solution (exactly symmetric)
  Eigen::MatrixXd K;            // [m x n]
  // ||A^T X A - X - A^T X B (R + B^T X B)^-1 B^T X A + Q||_F divided by
  // ||Q||_F + ||X||_F + ||A^T X A||_F + ||A^T X B (R + B^T X B)^-1 B^T X A||_F.
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  double balanced_residual = std::numeric_limits<double>::quiet_NaN();  // the same in the balanced units
  double u1_rcond = std::numeric_limits<double>::quiet_NaN();  // reciprocal condition of U1 (balanced)
  bool doubling = false;  // X came from structured doubling (the QZ could not separate |z| = 1)
  int newton_steps = 0;  // Newton (Hewer) refinement steps kept (0..2)
  double spectral_radius = std::numeric_limits<double>::quiet_NaN();  // of A - B K
  Eigen::VectorXcd closed_loop_poles;  // eig(A - B K)
};

struct DareOptions {
  double max_relative_residual = 1e-8;
  double refine_above = 1e-13;  // Newton steps while the residual is above this
  double min_rcond = 1e-13;
};

// Never throws for numerical reasons (status instead).
DareResult solve_dare(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
                      const DareOptions& options = {});

// DareResult::relative_residual of a given X.
double dare_relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
                              const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace buckle::numerics
