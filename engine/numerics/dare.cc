#include "engine/numerics/dare.h"

// DARE by the generalised Schur method.
//
// References
//   T. Pappas, A. J. Laub and N. R. Sandell, "On the numerical solution of the discrete-time
//     algebraic Riccati equation", IEEE Trans. Automatic Control 25(4):631-641, 1980. (The
//     symplectic pencil L - lambda M without A^-1, X = U2 U1^-1 from its stable deflating
//     subspace.)
//   W. F. Arnold III and A. J. Laub, "Generalized eigenproblem algorithms and software for
//     algebraic Riccati equations", Proc. IEEE 72(12):1746-1754, 1984. (QZ on the pencil,
//     balancing it first, judging the result by its residual.)
//   LAPACK dggbal (Ward 1981 scaling of a pencil), dgges (ordered generalised real Schur form).
//
// Why the pencil gives the DARE: with p = X x on the subspace, the first block row
// A x = lambda (x + G X x) says lambda is an eigenvalue of (I + G X)^-1 A = A - B K, the
// second -Q x + X x = lambda A^T X x says X - Q = A^T X (A - B K), which is the DARE.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/numerics/dense_eigenvalues.h"

extern "C" {
using lapack_select3 = int (*)(const double*, const double*, const double*);
void dggbal_(const char* job, const int* n, double* A, const int* lda, double* B, const int* ldb, int* ilo, int* ihi,
             double* lscale, double* rscale, double* work, int* info);
void dgges_(const char* jobvsl, const char* jobvsr, const char* sort, lapack_select3 selctg, const int* n, double* A,
            const int* lda, double* B, const int* ldb, int* sdim, double* alphar, double* alphai, double* beta,
            double* vsl, const int* ldvsl, double* vsr, const int* ldvsr, double* work, const int* lwork, int* bwork,
            int* info);
}

namespace buckle::numerics {
namespace {

// Inside the unit circle: |alpha| < |beta| (beta >= 0 from dgges; an infinite eigenvalue,
// beta = 0, is outside).
int inside_unit_circle(const double* ar, const double* ai, const double* b) {
  return (*ar) * (*ar) + (*ai) * (*ai) < (*b) * (*b) ? 1 : 0;
}

std::string format_g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

DareResult refuse(DareStatus s, std::string message) {
  DareResult r;
  r.status = s;
  r.message = std::move(message);
  return r;
}

bool symmetric(const Eigen::MatrixXd& X) {
  const double scale = X.cwiseAbs().maxCoeff();
  return (X - X.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * scale;
}

struct Terms {
  Eigen::MatrixXd residual;
  double denominator = 0;
};

Terms residual_terms(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd AXA = A.transpose() * X * A;
  const Eigen::MatrixXd BXA = B.transpose() * X * A;
  const Eigen::MatrixXd S = R + B.transpose() * X * B;
  const Eigen::MatrixXd corr = BXA.transpose() * S.ldlt().solve(BXA);
  Terms t;
  t.residual = AXA - X - corr + Q;
  t.denominator = Q.norm() + X.norm() + AXA.norm() + corr.norm();
  return t;
}

// One Newton (Hewer 1971) step from X: with K = (R + B^T X B)^-1 B^T X A and A_k = A - B K,
// the next X solves the Stein equation X+ = A_k^T X+ A_k + Q + K^T R K (by its Kronecker form:
// n <= ~30 here, so the n^2 x n^2 LU is cheap next to a design).
Eigen::MatrixXd newton_step(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                            const Eigen::MatrixXd& R, const Eigen::MatrixXd& X) {
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd K = (R + B.transpose() * X * B).ldlt().solve(B.transpose() * X * A);
  const Eigen::MatrixXd Ak = A - B * K;
  const Eigen::MatrixXd rhs = Q + K.transpose() * R * K;
  // vec(Ak^T X Ak) = (Ak^T kron Ak^T) vec(X), column-major vec.
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(n * n, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) S.block(j * n, i * n, n, n) -= Ak(i, j) * Ak.transpose();
  const Eigen::VectorXd x = S.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), n * n));
  Eigen::MatrixXd Xn = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return 0.5 * (Xn + Xn.transpose());
}

// Structured doubling (Chu, Fan & Lin 2005): A_0 = A, G_0 = G, H_0 = Q,
//   W = I + G_k H_k,  A_k+1 = A_k W^-1 A_k,  G_k+1 = G_k + A_k W^-1 G_k A_k^T,
//   H_k+1 = H_k + A_k^T H_k W^-1 A_k  ->  X,
// converging quadratically with the rate rho(A - B K)^(2^k), so also where closed-loop
// eigenvalues sit within 1e-6 of the unit circle (lightly damped, unweighted modes), where the
// ordered QZ cannot tell lambda from 1 / lambda. Empty if it does not converge in 80 steps.
Eigen::MatrixXd doubling(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& G0, const Eigen::MatrixXd& Q) {
  const int n = static_cast<int>(A0.rows());
  Eigen::MatrixXd A = A0, G = G0, H = Q;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k < 80; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + G * H);
    const Eigen::MatrixXd WA = W.solve(A), WG = W.solve(G);
    const Eigen::MatrixXd Hn = H + A.transpose() * H * WA;
    G = G + A * WG * A.transpose();
    G = 0.5 * (G + G.transpose());
    A = A * WA;
    const double change = (Hn - H).norm();
    H = 0.5 * (Hn + Hn.transpose());
    if (!H.allFinite()) return {};
    if (change <= 1e-15 * H.norm()) return H;
  }
  return {};
}

}  // namespace

const char* to_string(DareStatus s) {
  switch (s) {
    case DareStatus::ok: return "ok";
    case DareStatus::no_stable_solution: return "no stabilising solution";
    case DareStatus::ill_conditioned: return "ill-conditioned";
    case DareStatus::invalid_input: return "invalid input";
  }
  return "?";
}

double dare_relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
                              const Eigen::Ref<const Eigen::MatrixXd>& X) {
  const Eigen::MatrixXd Qs = 0.5 * (Q + Q.transpose());
  const Terms t = residual_terms(A, B, Qs, R, X);
  return t.denominator > 0 ? t.residual.norm() / t.denominator : 0.0;
}

DareResult solve_dare(const Eigen::Ref<const Eigen::MatrixXd>& A_in, const Eigen::Ref<const Eigen::MatrixXd>& B_in,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q_in, const Eigen::Ref<const Eigen::MatrixXd>& R_in,
                      const DareOptions& options) {
  const int n = static_cast<int>(A_in.rows()), m = static_cast<int>(B_in.cols());
  if (n < 1 || m < 1 || A_in.cols() != n || B_in.rows() != n || Q_in.rows() != n || Q_in.cols() != n ||
      R_in.rows() != m || R_in.cols() != m)
    return refuse(DareStatus::invalid_input, "matrix sizes do not fit (A n x n, B n x m, Q n x n, R m x m)");
  if (!A_in.allFinite() || !B_in.allFinite() || !Q_in.allFinite() || !R_in.allFinite())
    return refuse(DareStatus::invalid_input, "a matrix has a non-finite entry");
  if (!symmetric(Q_in) || !symmetric(R_in)) return refuse(DareStatus::invalid_input, "Q or R is not symmetric");
  const Eigen::MatrixXd R = 0.5 * (R_in + R_in.transpose());
  // A change of state units x = D x' (D = dgebal's powers of two for A, exact): A' = D^-1 A D,
  // B' = D^-1 B, Q' = D Q D, X = D^-1 X' D^-1. Design models whose states span 1e-6 (modal
  // coordinates) to 1e2 (forces) need it: without it the Schur and Newton steps stall at
  // residuals of 1e-6.
  const Eigen::VectorXd d = simulate::balancing_scale(A_in);
  const Eigen::MatrixXd A = d.cwiseInverse().asDiagonal() * A_in * d.asDiagonal();
  const Eigen::MatrixXd B = d.cwiseInverse().asDiagonal() * B_in;
  const Eigen::MatrixXd Q = d.asDiagonal() * (0.5 * (Q_in + Q_in.transpose())) * d.asDiagonal();
  const Eigen::LLT<Eigen::MatrixXd> llt(R);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> r_eig(R, Eigen::EigenvaluesOnly);
  if (llt.info() != Eigen::Success || !(r_eig.eigenvalues().minCoeff() > m * 1e-15 * r_eig.eigenvalues().maxCoeff()))
    return refuse(DareStatus::invalid_input, "R is not positive definite");

  // G = B R^-1 B^T = W^T W, W = L^-1 B^T: symmetric positive semi-definite by construction.
  const Eigen::MatrixXd W = llt.matrixL().solve(B.transpose());
  const Eigen::MatrixXd G = W.transpose() * W;
  const int n2 = 2 * n;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n2, n2), M = Eigen::MatrixXd::Zero(n2, n2);
  L.topLeftCorner(n, n) = A;
  L.bottomLeftCorner(n, n) = -Q;
  L.bottomRightCorner(n, n).setIdentity();
  M.topLeftCorner(n, n).setIdentity();
  M.topRightCorner(n, n) = G;
  M.bottomRightCorner(n, n) = A.transpose();

  int ilo = 0, ihi = 0, info = 0;
  std::vector<double> lscale(n2), rscale(n2), bal_work(6 * n2);
  dggbal_("S", &n2, L.data(), &n2, M.data(), &n2, &ilo, &ihi, lscale.data(), rscale.data(), bal_work.data(), &info);
  if (info != 0) return refuse(DareStatus::ill_conditioned, "dggbal failed");

  std::vector<double> ar(n2), ai(n2), be(n2);
  Eigen::MatrixXd VSL(n2, n2), VSR(n2, n2);
  std::vector<int> bwork(n2);
  int sdim = 0, lwork = -1;
  double query = 0;
  dgges_("N", "V", "S", inside_unit_circle, &n2, L.data(), &n2, M.data(), &n2, &sdim, ar.data(), ai.data(),
         be.data(), VSL.data(), &n2, VSR.data(), &n2, &query, &lwork, bwork.data(), &info);
  lwork = std::max(static_cast<int>(query), 8 * n2 + 16);
  std::vector<double> work(lwork);
  dgges_("N", "V", "S", inside_unit_circle, &n2, L.data(), &n2, M.data(), &n2, &sdim, ar.data(), ai.data(),
         be.data(), VSL.data(), &n2, VSR.data(), &n2, work.data(), &lwork, bwork.data(), &info);
  // info n2 + 2 / n2 + 3: the reordering could not keep the eigenvalues on their side of
  // |z| = 1 (eigenvalues within rounding of the circle); doubling below takes over.
  const bool reordered = info == 0;
  if (info != 0 && info != n2 + 2 && info != n2 + 3)
    return refuse(DareStatus::ill_conditioned, "dgges failed (info " + std::to_string(info) + ")");

  // X' = U2' U1'^-1 on the balanced pencil (U1' judged there: the scaling itself would make a
  // well-determined U1 look singular), then back: the right scaling acts on the rows of the
  // subspace basis, [U1; U2] = diag(r) [U1'; U2'], so X = diag(r_2) X' diag(r_1)^-1.
  const Eigen::MatrixXd U = VSR.leftCols(n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(U.topRows(n).transpose());
  DareResult r;
  r.u1_rcond = lu.rcond();
  Eigen::MatrixXd X;
  if (reordered && sdim == n && r.u1_rcond >= options.min_rcond) {
    // X' = U2' U1'^-1, i.e. U1'^T X'^T = U2'^T.
    X = lu.solve(U.bottomRows(n).transpose()).transpose();
    for (int i = 0; i < n; ++i) X.row(i) *= rscale[n + i];
    for (int j = 0; j < n; ++j) X.col(j) /= rscale[j];
    X = 0.5 * (X + X.transpose());
  }
  if (X.size() == 0 || !X.allFinite() || dare_relative_residual(A, B, Q, R, X) > options.max_relative_residual) {
    // The QZ could not separate the eigenvalues near the unit circle: structured doubling.
    Eigen::MatrixXd Y = doubling(A, G, Q);
    if (Y.size() == 0) {
      if (sdim != n)
        return refuse(DareStatus::no_stable_solution,
                      "the symplectic pencil has " + std::to_string(sdim) +
                          " eigenvalues inside the unit circle, not " + std::to_string(n) +
                          " (a mode on the unit circle, or an unstable mode that B cannot reach)");
      r.status = DareStatus::ill_conditioned;
      r.message = "the stable subspace's U1 is singular (rcond " + format_g(r.u1_rcond) +
                  ") and structured doubling did not converge";
      return r;
    }
    X = std::move(Y);
    r.doubling = true;
  }
  if (!X.allFinite()) {
    r.status = DareStatus::ill_conditioned;
    r.message = "X is not finite";
    return r;
  }
  const Terms t = residual_terms(A, B, Q, R, X);
  r.relative_residual = t.denominator > 0 ? t.residual.norm() / t.denominator : 0.0;
  // Newton refinement (at most two steps, each kept only if it lowers the residual): the Schur
  // step alone leaves ~1e-8 on the stiff, badly scaled design models of integral_lqg.
  for (int step = 0; step < 2 && r.relative_residual > options.refine_above; ++step) {
    const Eigen::MatrixXd Xn = newton_step(A, B, Q, R, X);
    if (!Xn.allFinite()) break;
    const Terms tn = residual_terms(A, B, Q, R, Xn);
    const double res = tn.denominator > 0 ? tn.residual.norm() / tn.denominator : 0.0;
    if (!(res < r.relative_residual)) break;
    X = Xn;
    r.relative_residual = res;
    ++r.newton_steps;
  }
  // Back to the caller's units; K and the closed loop there.
  r.balanced_residual = r.relative_residual;
  X = d.cwiseInverse().asDiagonal() * X * d.cwiseInverse().asDiagonal();
  X = 0.5 * (X + X.transpose());
  r.relative_residual = dare_relative_residual(A_in, B_in, Q_in, R, X);
  const Eigen::MatrixXd S = R + B_in.transpose() * X * B_in;
  const Eigen::MatrixXd K = S.ldlt().solve(B_in.transpose() * X * A_in);
  r.closed_loop_poles = simulate::dense_eigenvalues(A_in - B_in * K);  // balanced (dgebal 'B')
  r.spectral_radius = r.closed_loop_poles.cwiseAbs().maxCoeff();
  if (!(r.relative_residual <= options.max_relative_residual)) {
    r.status = DareStatus::ill_conditioned;
    r.message = "relative residual " + format_g(r.relative_residual) + " too large";
    return r;
  }
  if (!(r.spectral_radius < 1.0)) {
    r.status = DareStatus::ill_conditioned;
    r.message = "the closed loop of the computed gain is not stable (spectral radius " +
                std::to_string(r.spectral_radius) + ")";
    return r;
  }
  r.status = DareStatus::ok;
  r.X = std::move(X);
  r.K = K;
  return r;
}

}  // namespace buckle::numerics
