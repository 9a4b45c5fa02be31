#include "engine/numerics/care.h"

// CARE by the Schur-vector method.
//
// References
//   A. J. Laub, "A Schur method for solving algebraic Riccati equations", IEEE Trans. Automatic
//     Control 24(6):913-921, 1979. (The method: P = U21 U11^-1 from an orthonormal basis of the
//     stable invariant subspace of the Hamiltonian, taken from an ordered real Schur form.)
//   W. F. Arnold III and A. J. Laub, "Generalized eigenproblem algorithms and software for
//     algebraic Riccati equations", Proc. IEEE 72(12):1746-1754, 1984. (The practical Schur
//     method: scaling of the problem before the eigen-decomposition, and judging the computed
//     solution by its residual and by the conditioning of U11.)
//   P. Benner, "Symplectic balancing of Hamiltonian matrices", SIAM J. Sci. Comput.
//     22(5):1885-1904, 2001. (Why the diagonal scaling must be D = diag(D1, D1^-1): it keeps H
//     Hamiltonian, i.e. it is a change of state units, so the scaled H is again the Hamiltonian
//     of a CARE and U11, P of the scaled problem keep their meaning.)
//   B. N. Parlett and C. Reinsch, "Balancing a matrix for calculation of eigenvalues and
//     eigenvectors", Numer. Math. 13:293-304, 1969. (The power-of-two balancing iteration.)
//   N. J. Higham, "FORTRAN codes for estimating the one-norm of a real or complex matrix",
//     ACM TOMS 14(4):381-396, 1988. (The rcond estimate, as in LAPACK dgecon / Eigen's LU.)
//   D. L. Kleinman, "On an iterative technique for Riccati equation computations", IEEE Trans.
//     Automatic Control 13(1):114-115, 1968. (Newton's method on the CARE; one step of it is
//     the refinement of step 6.)
//
// Steps
//   1. Validate sizes, finiteness, symmetry of Q and R (|X - X^T|_max <= 1e-10 |X|_max; then
//      symmetrised), R positive definite (lambda_min(R) > m eps lambda_max(R)).
//   2. G = W^T W with W = L^-1 B^T, R = L L^T (Cholesky): symmetric PSD by construction.
//   3. Balancing with D = diag(d), d_i powers of two (exact in floating point), as the state
//      change x = D x': A' = D^-1 A D, G' = D^-1 G D^-1, Q' = D Q D, and H' = diag(D^-1, D) H
//      diag(D, D^-1) is the Hamiltonian of that CARE, whose solution is P' = D P D. Row/column
//      i and n+i of a Hamiltonian carry the same entries (column n+i of H is row i of H
//      rearranged, row n+i is column i), so one d_i balances both pairs. d_i is chosen, index
//      by index and sweep by sweep, to minimise the off-diagonal 1-norm of H' exactly: the
//      entries touched by d_i -> f d_i add up to
//         phi(f) = a f + b f^2 + c / f + e / f^2,
//         a = 2 (sum_{j!=i} |A_ji| + sum_{j!=i} |Q_ij|),  b = |Q_ii|,
//         c = 2 (sum_{j!=i} |A_ij| + sum_{j!=i} |G_ij|),  e = |G_ii|,
//      which is convex in log f, so a walk over powers of two finds the best f; it is applied
//      when it lowers phi by 5 % (the Parlett-Reinsch acceptance rule), which makes the norm
//      decrease strictly and the iteration terminate (capped at 100 sweeps regardless).
//      Indices whose row or column is empty off the diagonal are skipped (phi monotone).
//   4. Real Schur form H' = U T U^T by LAPACK dgees, ordered with the selector Re(lambda) < 0
//      (dgees itself permutes, dgebal 'P', but does not scale). Refusals (not_stabilizable):
//      sdim != n (no n-dimensional stable subspace: eigenvalues on the axis), dgees info =
//      2n+1 / 2n+2 (the reordering could not keep eigenvalues on their side of Re = 0), and
//      eigenvalues that cannot be told apart from the axis. That last test is relative to each
//      eigenvalue's own condition: the Schur form is backward stable, H' + E with ||E|| ~ eps
//      ||H'||, which moves lambda_j by up to eps ||H'|| kappa_j to first order (kappa_j = 1/s_j,
//      s_j = |y_j^H x_j| from LAPACK dtrevc + dtrsna, computed only for the stable eigenvalues
//      with |Re| < 1e-2 ||H'||); lambda_j is refused unless
//         |Re lambda_j| > axis_factor * eps * ||H'||_F * kappa_j      (axis_factor = 100).
//      Why not a fixed relative threshold: an undetectable undamped mode puts a 2 x 2 Jordan
//      block of H on the axis, and rounding splits it to Re ~ 1e-10 .. 1e-9 ||H'|| with
//      kappa ~ 1e7 (observed over random rotations of such a system, see the tests), while the
//      paper-like integral-LQR model with the weights of the tests has genuine closed-loop
//      poles at -8.6e-4 rad/s, i.e. 8e-8 ||H'|| (slow integral action), with kappa ~ 5e3: a
//      fixed threshold between 1e-9 and 8e-8 would be a coin toss, the kappa test separates
//      the two by 5 orders of magnitude (clearance |Re| / (eps ||H'|| kappa) ~6e4 vs 0.05 ..
//      0.6). Without it, all eight rotated undetectable systems of the tests would be
//      returned as "ok" with residual 1e-16 and closed-loop poles at Re ~ -2e-9.
//   5. P' = U21 U11^-1 by LU with partial pivoting (solve U11^T P'^T = U21^T), the Higham
//      estimate of rcond_1(U11) from the same LU; refused (ill_conditioned) when rcond <
//      min_rcond. If the subspace exists but U11 is singular, the usual cause is an unstable
//      mode that B cannot reach (its stable partner eigenvector lies in the costate space):
//      a PBH rank test on the balanced (A', B') names that mode, and the status is then
//      not_stabilizable rather than ill_conditioned.
//   6. Symmetrise P' (its asymmetry is reported), undo the scaling P = D^-1 P' D^-1 (exact),
//      the residual in the caller's coordinates; if it exceeds refine_above (1e-13), one
//      Newton step (newton_step below, using the Schur form already at hand) and keep it if
//      the residual drops. The Schur step alone is limited to ~ eps ||H'|| / gap, with gap the
//      distance between the stable and unstable eigenvalues; for the paper-like model that is
//      2 * 8.6e-4 against ||H'|| ~ 1e4, hence Schur residuals of 1e-10 .. 1.5e-8, which the
//      Newton step takes to 1e-16 .. 1e-14. Then K = R^-1 B^T P by the Cholesky factor, the
//      closed-loop poles eig(A - B K) afresh from K (LAPACK dgeev, which balances), and the
//      final checks (finite, residual <= max_relative_residual, all poles Re < 0).
//
// Cost for n = 12 (H is 24 x 24): dominated by dgees on H (~70 % with reference LAPACK),
// then dgeev on A - B K; the eigenvalue conditions and the Newton step add ~10 %. No
// allocation inside any loop; the LAPACK workspaces are thread_local and queried once per
// thread and size.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <vector>

extern "C" {
// LAPACK (reference, Fortran ABI; LOGICAL is a 4-byte int, hidden string lengths at the end).
using lapack_select2 = int (*)(const double* wr, const double* wi);
void dgees_(const char* jobvs, const char* sort, lapack_select2 select, const int* n, double* a,
            const int* lda, int* sdim, double* wr, double* wi, double* vs, const int* ldvs,
            double* work, const int* lwork, int* bwork, int* info, std::size_t jobvs_len,
            std::size_t sort_len);
void dtrevc_(const char* side, const char* howmny, int* select, const int* n, const double* t,
             const int* ldt, double* vl, const int* ldvl, double* vr, const int* ldvr,
             const int* mm, int* m, double* work, int* info, std::size_t side_len,
             std::size_t howmny_len);
void dtrsna_(const char* job, const char* howmny, const int* select, const int* n,
             const double* t, const int* ldt, const double* vl, const int* ldvl, const double* vr,
             const int* ldvr, double* s, double* sep, const int* mm, int* m, double* work,
             const int* ldwork, int* iwork, int* info, std::size_t job_len,
             std::size_t howmny_len);
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info, std::size_t jobvl_len,
            std::size_t jobvr_len);
void dtrsyl_(const char* trana, const char* tranb, const int* isgn, const int* m, const int* n,
             const double* a, const int* lda, const double* b, const int* ldb, double* c,
             const int* ldc, double* scale, int* info, std::size_t trana_len,
             std::size_t tranb_len);
}

namespace buckle::control {

const char* to_string(CareStatus status) {
  switch (status) {
    case CareStatus::ok: return "ok";
    case CareStatus::not_stabilizable: return "not_stabilizable";
    case CareStatus::ill_conditioned: return "ill_conditioned";
    case CareStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kSymmetryTolerance = 1e-10;  // relative, for Q and R on input
constexpr double kPbhTolerance = 1e-10;       // relative sigma_min of a PBH matrix: rank defect
constexpr double kAxisScreen = 1e-2;          // |Re lambda| / ||H|| below which kappa is computed
constexpr int kMaxBalanceSweeps = 100;
constexpr int kMaxBalanceExponent = 60;  // |log2 f| per step; later sweeps can go further

int select_open_left_half_plane(const double* wr, const double* /*wi*/) { return *wr < 0.0; }

// LAPACK workspaces of one thread for one state dimension n (H is 2n x 2n); one workspace
// query per routine, repeated only when n changes.
struct Workspace {
  int n = -1;
  Eigen::MatrixXd H, U;       // [2n x 2n] Hamiltonian -> Schur form T; Schur vectors
  Eigen::VectorXd wr, wi;     // [2n] eigenvalues of H (ordered: stable first)
  std::vector<double> work;   // dgees
  std::vector<int> bwork;     // dgees
  std::vector<int> select;    // [2n] dtrevc / dtrsna selection
  Eigen::MatrixXd VL, VR;     // [2n x 2n] selected eigenvectors of T
  Eigen::VectorXd s;          // [2n] reciprocal eigenvalue condition numbers
  Eigen::VectorXd s_packed;   // [2n] the same as dtrsna returns them (selected ones only)
  std::vector<double> trevc_work;  // [3 * 2n]
  Eigen::MatrixXd Ac;         // [n x n] closed loop, overwritten by dgeev
  Eigen::VectorXd cl_wr, cl_wi;
  std::vector<double> geev_work;
};

Workspace& workspace(int n) {
  thread_local Workspace ws;
  if (ws.n == n) return ws;
  const int n2 = 2 * n;
  ws.H.resize(n2, n2);
  ws.U.resize(n2, n2);
  ws.wr.resize(n2);
  ws.wi.resize(n2);
  ws.bwork.assign(n2, 0);
  ws.select.assign(n2, 0);
  ws.VL.resize(n2, n2);
  ws.VR.resize(n2, n2);
  ws.s.resize(n2);
  ws.s_packed.resize(n2);
  ws.trevc_work.assign(3 * static_cast<std::size_t>(n2), 0.0);
  ws.Ac.resize(n, n);
  ws.cl_wr.resize(n);
  ws.cl_wi.resize(n);
  int lwork = -1, sdim = 0, info = 0, one = 1;
  double query = 0.0, dummy = 0.0;
  ws.H.setIdentity();
  dgees_("V", "S", select_open_left_half_plane, &n2, ws.H.data(), &n2, &sdim, ws.wr.data(),
         ws.wi.data(), ws.U.data(), &n2, &query, &lwork, ws.bwork.data(), &info, 1, 1);
  ws.work.assign(std::max<std::size_t>(3 * n2, info == 0 ? static_cast<std::size_t>(query) : 0),
                 0.0);
  lwork = -1;
  info = 0;
  query = 0.0;
  ws.Ac.setIdentity();
  dgeev_("N", "N", &n, ws.Ac.data(), &n, ws.cl_wr.data(), ws.cl_wi.data(), &dummy, &one, &dummy,
         &one, &query, &lwork, &info, 1, 1);
  ws.geev_work.assign(
      std::max<std::size_t>(3 * n, info == 0 ? static_cast<std::size_t>(query) : 0), 0.0);
  ws.n = n;
  return ws;
}

// Reciprocal condition numbers s_j = |y_j^H x_j| (unit left/right eigenvectors) of the
// eigenvalues j with flag[j] set, of the quasi-triangular Schur form in ws.H (LAPACK dtrevc +
// dtrsna on T; orthogonal similarity leaves them unchanged). Others get s_j = NaN. Returns
// false if LAPACK reports an error.
bool eigenvalue_reciprocal_conditions(Workspace& ws, int n2) {
  int m = 0, info = 0, one = 1, idummy = 0;
  const int mm = n2;
  std::vector<int>& sel = ws.select;
  // A complex pair is selected through its first index (dtrevc's convention).
  for (int j = 0; j < n2; ++j)
    if (ws.wi(j) > 0.0 && j + 1 < n2 && sel[j + 1]) {
      sel[j] = 1;
      sel[j + 1] = 0;
    }
  dtrevc_("B", "S", sel.data(), &n2, ws.H.data(), &n2, ws.VL.data(), &n2, ws.VR.data(), &n2, &mm,
          &m, ws.trevc_work.data(), &info, 1, 1);
  if (info != 0) return false;
  Eigen::VectorXd& packed = ws.s_packed;
  double sep_dummy = 0.0, wdummy = 0.0;
  dtrsna_("E", "S", sel.data(), &n2, ws.H.data(), &n2, ws.VL.data(), &n2, ws.VR.data(), &n2,
          packed.data(), &sep_dummy, &mm, &m, &wdummy, &one, &idummy, &info, 1, 1);
  if (info != 0) return false;
  ws.s.setConstant(std::numeric_limits<double>::quiet_NaN());
  int k = 0;
  for (int j = 0; j < n2; ++j) {
    const bool pair = ws.wi(j) != 0.0 && j + 1 < n2;
    if (pair) {
      if (sel[j] || sel[j + 1]) {
        ws.s(j) = ws.s(j + 1) = packed(k);
        k += 2;
      }
      ++j;
    } else if (sel[j]) {
      ws.s(j) = packed(k++);
    }
  }
  return true;
}

std::string format_complex(std::complex<double> z) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g %c %.6gi", z.real(), z.imag() < 0 ? '-' : '+',
                std::abs(z.imag()));
  return buf;
}

std::string format_double(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

CareResult failure(CareResult r, CareStatus status, std::string message) {
  r.status = status;
  r.message = std::move(message);
  r.P.resize(0, 0);
  r.K.resize(0, 0);
  return r;
}

// One Newton (Kleinman 1968) step on the balanced CARE, i.e. a defect correction: with
// Ac = A - G P and the residual Res(P), solve the Lyapunov equation
//   Ac^T X + X Ac = -Res(P)
// and return P + X. The Schur form of H already provides the closed loop in triangular form:
// H [U11; U21] = [U11; U21] T11 and P = U21 U11^-1 give Ac = U11 T11 U11^-1, so with
// Y = U11^T X U11 the equation becomes the quasi-triangular Sylvester equation
//   T11^T Y + Y T11 = -U11^T Res U11        (LAPACK dtrsyl; T11 has only stable eigenvalues)
// and X = U11^-T Y U11^-1 by the LU of U11 that formed P. No second eigen-decomposition. That
// Ac is exact only up to the subspace error makes this an inexact Newton step, which still
// squares the error to first order (the Jacobian error is itself of the size of the error).
// Newton converges quadratically, so one step takes the residual of 1e-9 (the Schur method's
// accuracy when H has eigenvalues much closer to the axis than ||H||, see the header comment)
// down to rounding level. Returns false if LAPACK fails (the caller keeps P).
bool newton_step(Workspace& ws, const Eigen::PartialPivLU<Eigen::MatrixXd>& lu_U11,
                 const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                 Eigen::MatrixXd& P) {
  const int n = static_cast<int>(A.rows()), n2 = 2 * n;
  const Eigen::MatrixXd AtP = A.transpose() * P;
  const Eigen::MatrixXd C = -(AtP + AtP.transpose() - P * (G * P) + Q);
  const auto U11 = ws.U.topLeftCorner(n, n);
  Eigen::MatrixXd Y = U11.transpose() * C * U11;
  const int isgn = 1;
  double scale = 1.0;
  int info = 0;
  // T11 is the leading n x n block of the Schur form kept in ws.H (leading dimension 2n).
  dtrsyl_("T", "N", &isgn, &n, &n, ws.H.data(), &n2, ws.H.data(), &n2, Y.data(), &n, &scale,
          &info, 1, 1);
  if (info < 0 || !(scale > 0.0)) return false;
  const Eigen::MatrixXd Z = lu_U11.transpose().solve(Y);  // U11^-T Y
  const Eigen::MatrixXd Zt = Z.transpose();
  const Eigen::MatrixXd Xt = lu_U11.transpose().solve(Zt);  // (Z U11^-1)^T
  const Eigen::MatrixXd X = (0.5 / scale) * (Xt + Xt.transpose());
  if (!X.allFinite()) return false;
  P += X;
  return true;
}

// ---- step 1 -------------------------------------------------------------------------------

bool symmetric_enough(const Eigen::MatrixXd& X) {
  const double scale = X.cwiseAbs().maxCoeff();
  return (X - X.transpose()).cwiseAbs().maxCoeff() <= kSymmetryTolerance * scale;
}

std::string size_text(const Eigen::Ref<const Eigen::MatrixXd>& X) {
  return std::to_string(X.rows()) + " x " + std::to_string(X.cols());
}

// Empty string if the input is fine, else the reason.
std::string validate(const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::MatrixXd>& B,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q,
                     const Eigen::Ref<const Eigen::MatrixXd>& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (n < 1 || A.cols() != n)
    return "A must be square with at least one row, it is " + size_text(A);
  if (B.rows() != n || m < 1)
    return "B must have as many rows as A (" + std::to_string(n) +
           ") and at least one column, it is " + size_text(B);
  if (Q.rows() != n || Q.cols() != n)
    return "Q must be " + std::to_string(n) + " x " + std::to_string(n) + " like A, it is " +
           size_text(Q);
  if (R.rows() != m || R.cols() != m)
    return "R must be " + std::to_string(m) + " x " + std::to_string(m) +
           " (one row per column of B), it is " + size_text(R);
  if (!A.allFinite()) return "A has a non-finite entry (NaN or infinity)";
  if (!B.allFinite()) return "B has a non-finite entry (NaN or infinity)";
  if (!Q.allFinite()) return "Q has a non-finite entry (NaN or infinity)";
  if (!R.allFinite()) return "R has a non-finite entry (NaN or infinity)";
  if (!symmetric_enough(Q)) return "Q is not symmetric (|Q - Q^T| > 1e-10 max|Q|)";
  if (!symmetric_enough(R)) return "R is not symmetric (|R - R^T| > 1e-10 max|R|)";
  return {};
}

// ---- step 3 -------------------------------------------------------------------------------

// Symplectic power-of-two balancing of H = [A, -G; -Q, -A^T], applied in place to A, G, Q
// (x = D x'); returns d. See the header comment of this file for the objective.
Eigen::VectorXd balance_symplectic(Eigen::MatrixXd& A, Eigen::MatrixXd& G, Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < kMaxBalanceSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double aii = std::abs(A(i, i)), gii = std::abs(G(i, i)), qii = std::abs(Q(i, i));
      const double col = A.col(i).cwiseAbs().sum() - aii + Q.col(i).cwiseAbs().sum() - qii;
      const double row = A.row(i).cwiseAbs().sum() - aii + G.col(i).cwiseAbs().sum() - gii;
      const double a = 2.0 * col, b = qii, c = 2.0 * row, e = gii;
      if (a + b == 0.0 || c + e == 0.0) continue;
      auto phi = [&](int k) {
        const double f = std::ldexp(1.0, k);
        return a * f + b * f * f + c / f + e / (f * f);
      };
      const double phi0 = phi(0);
      int k = 0;
      double best = phi0;
      const int step = phi(1) < phi0 ? 1 : -1;
      while (std::abs(k + step) <= kMaxBalanceExponent) {
        const double next = phi(k + step);
        if (!(next < best)) break;
        best = next;
        k += step;
      }
      if (k == 0 || !(best < 0.95 * phi0)) continue;
      const double f = std::ldexp(1.0, k);
      A.col(i) *= f;
      A.row(i) /= f;
      G.col(i) /= f;
      G.row(i) /= f;
      Q.col(i) *= f;
      Q.row(i) *= f;
      d(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return d;
}

// ---- diagnosis of a failure (cold path) ---------------------------------------------------

struct ModeDiagnosis {
  bool found = false;
  std::complex<double> lambda;
  double sigma = 0.0;  // relative smallest singular value of the PBH matrix
};

// Smallest relative singular value of the PBH matrix [A - lambda I, B] (controllability) over
// the eigenvalues of A with Re(lambda) >= -re_floor (the modes that must be reached), or of
// [A - lambda I; Q] (observability through Q) over those with |Re(lambda)| <= re_floor (the
// modes that must be seen: an unseen unstable mode is fine, the feedback still moves it).
ModeDiagnosis worst_mode(const Eigen::MatrixXd& A, const Eigen::MatrixXd& other,
                         bool controllability, double re_floor) {
  ModeDiagnosis out;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  if (es.info() != Eigen::Success) return out;
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXcd Ac = A.cast<std::complex<double>>();
  const Eigen::MatrixXcd Oc = other.cast<std::complex<double>>();
  const double scale =
      std::sqrt(A.squaredNorm() + other.squaredNorm()) + std::numeric_limits<double>::min();
  out.sigma = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::complex<double> lambda = es.eigenvalues()(j);
    if (lambda.real() < -re_floor || (!controllability && lambda.real() > re_floor)) continue;
    const Eigen::MatrixXcd shifted = Ac - lambda * Eigen::MatrixXcd::Identity(n, n);
    Eigen::MatrixXcd M;
    if (controllability) {  // [A - lambda I, B]
      M.resize(n, n + other.cols());
      M.leftCols(n) = shifted;
      M.rightCols(other.cols()) = Oc;
    } else {  // [A - lambda I; Q]
      M.resize(n + other.rows(), n);
      M.topRows(n) = shifted;
      M.bottomRows(other.rows()) = Oc;
    }
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    const double sigma = svd.singularValues()(n - 1) / scale;
    if (sigma < out.sigma) {
      out.found = true;
      out.sigma = sigma;
      out.lambda = lambda;
    }
  }
  return out;
}

std::string unreachable_text(const ModeDiagnosis& c) {
  return "(A, B) is not stabilisable: the mode of A at lambda = " + format_complex(c.lambda) +
         " is not in the open left half plane and the inputs cannot influence it (PBH test: "
         "sigma_min[A - lambda I, B] = " +
         format_double(c.sigma) +
         " relative to ||[A, B]||); no feedback gain can stabilise it. Add an actuator that "
         "acts on that mode or remove the mode from the design model";
}

// ||A^T X + X A - X G X + Q||_F / (||Q||_F + 2 ||A^T X||_F + ||X G X||_F) with G = W^T W.
double residual_ratio(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::MatrixXd& W,
                      const Eigen::MatrixXd& Q, const Eigen::Ref<const Eigen::MatrixXd>& X) {
  const Eigen::MatrixXd WX = W * X;
  const Eigen::MatrixXd AtX = A.transpose() * X;
  const Eigen::MatrixXd XGX = WX.transpose() * WX;
  const double denominator = Q.norm() + 2.0 * AtX.norm() + XGX.norm();
  const double residual = (AtX + AtX.transpose() - XGX + Q).norm();
  return denominator > 0.0 ? residual / denominator : residual;
}

}  // namespace

// ---- the solver ---------------------------------------------------------------------------

CareResult solve_care(const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                      const Eigen::Ref<const Eigen::MatrixXd>& B_in,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q_in,
                      const Eigen::Ref<const Eigen::MatrixXd>& R_in, const CareOptions& options) {
  CareResult r;
  if (std::string why = validate(A_in, B_in, Q_in, R_in); !why.empty())
    return failure(std::move(r), CareStatus::invalid_input, std::move(why));

  const Eigen::Index n = A_in.rows(), m = B_in.cols();
  const Eigen::MatrixXd Q = 0.5 * (Q_in + Q_in.transpose());
  const Eigen::MatrixXd R = 0.5 * (R_in + R_in.transpose());

  // Step 1 (cont.): R positive definite, numerically.
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(R, Eigen::EigenvaluesOnly);
    const double lo = es.eigenvalues()(0), hi = es.eigenvalues()(m - 1);
    if (es.info() != Eigen::Success || !(lo > static_cast<double>(m) * kEps * std::abs(hi)))
      return failure(std::move(r), CareStatus::invalid_input,
                     "R is not positive definite (eigenvalues from " + format_double(lo) +
                         " to " + format_double(hi) +
                         "): the input weight must be symmetric positive definite so that "
                         "every input costs");
  }

  // Step 2: G = B R^-1 B^T = W^T W.
  const Eigen::LLT<Eigen::MatrixXd> chol(R);
  const Eigen::MatrixXd W = chol.matrixL().solve(B_in.transpose());  // [m x n]

  // Step 3: balancing on copies.
  Eigen::MatrixXd As = A_in, Gs = W.transpose() * W, Qs = Q;
  const Eigen::VectorXd d =
      options.balance ? balance_symplectic(As, Gs, Qs) : Eigen::VectorXd::Ones(n);

  const int ni = static_cast<int>(n), n2 = 2 * ni;
  Workspace& ws = workspace(ni);
  ws.H.topLeftCorner(n, n) = As;
  ws.H.topRightCorner(n, n) = -Gs;
  ws.H.bottomLeftCorner(n, n) = -Qs;
  ws.H.bottomRightCorner(n, n) = -As.transpose();
  const double normH = ws.H.norm();
  if (!std::isfinite(normH))
    return failure(std::move(r), CareStatus::invalid_input,
                   "the Hamiltonian overflows (B R^-1 B^T or Q too large for double precision)");
  if (normH == 0.0)  // A = 0, G = 0, Q = 0: every P solves it, none stabilises
    return failure(std::move(r), CareStatus::not_stabilizable,
                   "A, B R^-1 B^T and Q are all zero: every mode sits at lambda = 0 and no "
                   "input reaches it");

  // Step 4: ordered real Schur form and the refusals at the imaginary axis.
  int sdim = 0, info = 0;
  const int lwork = static_cast<int>(ws.work.size());
  dgees_("V", "S", select_open_left_half_plane, &n2, ws.H.data(), &n2, &sdim, ws.wr.data(),
         ws.wi.data(), ws.U.data(), &n2, ws.work.data(), &lwork, ws.bwork.data(), &info, 1, 1);

  // Diagnosis of a refusal (cold path), always on balanced data so that the PBH ranks are
  // judged in sensible units.
  auto axis_message = [&](const std::string& what) {
    Eigen::MatrixXd Ab = A_in, Gb = W.transpose() * W, Qb = Q;
    const Eigen::VectorXd db = balance_symplectic(Ab, Gb, Qb);
    const Eigen::MatrixXd Bb = db.cwiseInverse().asDiagonal() * B_in;
    const double re_floor =
        1e-8 * std::sqrt(Ab.squaredNorm() + Gb.squaredNorm() + Qb.squaredNorm());
    const ModeDiagnosis c = worst_mode(Ab, Bb, true, re_floor);
    const ModeDiagnosis o = worst_mode(Ab, Qb, false, re_floor);
    std::string s = what;
    if (c.found && c.sigma < kPbhTolerance) {
      s += ". " + unreachable_text(c);
    } else if (o.found && o.sigma < kPbhTolerance) {
      s += ". The mode of A at lambda = " + format_complex(o.lambda) +
           " lies on the imaginary axis and the weight Q does not see it ((Q, A) not "
           "detectable, PBH test: sigma_min[A - lambda I; Q] = " +
           format_double(o.sigma) +
           " relative), so no stabilising solution exists. Weight that mode in Q or give it "
           "damping";
    } else {
      s += ". A closed loop would be (nearly) marginally stable: a mode of A on or near the "
           "imaginary axis is nearly unreachable by B or nearly unseen by Q";
    }
    return s;
  };

  if (info < 0 || (info >= 1 && info <= n2))
    return failure(std::move(r), CareStatus::ill_conditioned,
                   "the QR algorithm (LAPACK dgees) did not converge on the Hamiltonian (info = " +
                       std::to_string(info) + ")");
  if (info > n2)
    return failure(std::move(r), CareStatus::not_stabilizable,
                   axis_message("the Hamiltonian's eigenvalues could not be separated at the "
                                "imaginary axis (LAPACK dgees info = " +
                                std::to_string(info) + ")"));
  if (sdim != n)
    return failure(std::move(r), CareStatus::not_stabilizable,
                   axis_message("the Hamiltonian has " + std::to_string(sdim) +
                                " eigenvalues with Re < 0 instead of " + std::to_string(n) +
                                ": some lie on the imaginary axis"));
  {
    // |Re lambda_j| against the first-order perturbation bound eps ||H|| kappa_j of a
    // backward-stable Schur form, for the stable eigenvalues near the axis.
    double min_re = std::numeric_limits<double>::infinity();
    bool any = false;
    for (int j = 0; j < ni; ++j) {
      min_re = std::min(min_re, std::abs(ws.wr(j)));
      ws.select[j] = std::abs(ws.wr(j)) < kAxisScreen * normH;
      any = any || ws.select[j];
    }
    for (int j = ni; j < n2; ++j) ws.select[j] = 0;
    r.stability_margin = min_re / normH;
    r.axis_clearance = std::numeric_limits<double>::infinity();
    if (any) {
      if (!eigenvalue_reciprocal_conditions(ws, n2))
        return failure(std::move(r), CareStatus::ill_conditioned,
                       "the condition numbers of the Hamiltonian's eigenvalues could not be "
                       "computed (LAPACK dtrevc/dtrsna)");
      int worst = -1;
      for (int j = 0; j < ni; ++j) {
        if (std::isnan(ws.s(j))) continue;
        const double clearance = std::abs(ws.wr(j)) * ws.s(j) / (kEps * normH);
        if (clearance < r.axis_clearance) {
          r.axis_clearance = clearance;
          worst = j;
        }
      }
      if (worst >= 0 && !(r.axis_clearance > options.axis_factor)) {
        const std::complex<double> lambda(ws.wr(worst), ws.wi(worst));
        return failure(
            std::move(r), CareStatus::not_stabilizable,
            axis_message("the Hamiltonian's eigenvalue " + format_complex(lambda) +
                         " cannot be told apart from the imaginary axis: |Re lambda| = " +
                         format_double(std::abs(lambda.real()) / normH) +
                         " ||H|| is only " + format_double(r.axis_clearance) +
                         " times its rounding uncertainty eps ||H|| / s (eigenvalue condition "
                         "s = " + format_double(ws.s(worst)) + "), refused below " +
                         format_double(options.axis_factor)));
      }
    }
  }

  // Step 5: P' = U21 U11^-1.
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(ws.U.topLeftCorner(n, n));
  const double rcond = lu.rcond();
  r.condition_estimate = rcond > 0.0 ? 1.0 / rcond : std::numeric_limits<double>::infinity();
  if (!(rcond >= options.min_rcond)) {
    Eigen::MatrixXd Ab = A_in, Gb = W.transpose() * W, Qb = Q;
    const Eigen::VectorXd db = balance_symplectic(Ab, Gb, Qb);
    const Eigen::MatrixXd Bb = db.cwiseInverse().asDiagonal() * B_in;
    const ModeDiagnosis c = worst_mode(Ab, Bb, true, 0.0);
    if (c.found && c.sigma < kPbhTolerance)
      return failure(std::move(r), CareStatus::not_stabilizable, unreachable_text(c));
    return failure(std::move(r), CareStatus::ill_conditioned,
                   "U11 of the stable invariant subspace is singular to working precision "
                   "(estimated cond_1(U11) = " +
                       format_double(r.condition_estimate) + ", refused above " +
                       format_double(1.0 / options.min_rcond) +
                       "): P would be huge or inaccurate. (A, B) is nearly unstabilisable or "
                       "the weights are scaled beyond double precision");
  }
  Eigen::MatrixXd P = lu.transpose().solve(ws.U.bottomLeftCorner(n, n).transpose());  // P'^T
  const double normP = P.norm();
  r.asymmetry = normP > 0.0 ? (P - P.transpose()).norm() / normP : 0.0;
  P = 0.5 * (P + P.transpose()).eval();

  // Step 6: back to the caller's units, residual, one Newton step if it is above
  // refine_above, gain, closed loop.
  const Eigen::VectorXd dinv = d.cwiseInverse();
  auto relative_residual = [&](const Eigen::MatrixXd& X) { return residual_ratio(A_in, W, Q, X); };
  Eigen::MatrixXd P_bal = P;
  P = dinv.asDiagonal() * P_bal * dinv.asDiagonal();
  r.relative_residual = relative_residual(P);
  r.schur_residual = r.relative_residual;
  if (P.allFinite() && r.relative_residual > options.refine_above) {
    Eigen::MatrixXd P1 = P_bal;
    if (newton_step(ws, lu, As, Gs, Qs, P1)) {
      P1 = dinv.asDiagonal() * P1 * dinv.asDiagonal();
      const double res1 = relative_residual(P1);
      if (res1 < r.relative_residual) {
        P = std::move(P1);
        r.relative_residual = res1;
        r.newton_steps = 1;
      }
    }
  }
  Eigen::MatrixXd K = chol.solve(B_in.transpose() * P);
  if (!P.allFinite() || !K.allFinite())
    return failure(std::move(r), CareStatus::ill_conditioned,
                   "the computed P or K is not finite (overflow): the problem is scaled beyond "
                   "double precision");

  // Closed-loop poles afresh from K (LAPACK dgeev, eigenvalues only, with balancing).
  ws.Ac = A_in - B_in * K;
  {
    const int lw = static_cast<int>(ws.geev_work.size()), one = 1;
    double dummy = 0.0;
    int cl_info = 0;
    dgeev_("N", "N", &ni, ws.Ac.data(), &ni, ws.cl_wr.data(), ws.cl_wi.data(), &dummy, &one,
           &dummy, &one, ws.geev_work.data(), &lw, &cl_info, 1, 1);
    if (cl_info != 0)
      return failure(std::move(r), CareStatus::ill_conditioned,
                     "the eigenvalues of the closed loop A - B K could not be computed (LAPACK "
                     "dgeev info = " + std::to_string(cl_info) + ")");
    r.closed_loop_poles.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) r.closed_loop_poles(j) = {ws.cl_wr(j), ws.cl_wi(j)};
  }
  if (!(r.relative_residual <= options.max_relative_residual))
    return failure(std::move(r), CareStatus::ill_conditioned,
                   "the computed P does not solve the Riccati equation to working accuracy "
                   "(relative residual " +
                       format_double(r.relative_residual) + " > " +
                       format_double(options.max_relative_residual) +
                       "); estimated cond_1(U11) = " + format_double(r.condition_estimate));
  const double max_re = ws.cl_wr.maxCoeff();
  if (!(max_re < 0.0))
    return failure(std::move(r), CareStatus::ill_conditioned,
                   "the computed gain does not stabilise the plant: eig(A - B K) has a pole at "
                   "Re = " +
                       format_double(max_re) +
                       " >= 0 (rounding in a nearly unstabilisable or badly scaled problem)");

  r.status = CareStatus::ok;
  r.P = std::move(P);
  r.K = std::move(K);
  return r;
}

double care_relative_residual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                              const Eigen::Ref<const Eigen::MatrixXd>& R,
                              const Eigen::Ref<const Eigen::MatrixXd>& P) {
  const Eigen::LLT<Eigen::MatrixXd> chol(0.5 * (R + R.transpose()));
  const Eigen::MatrixXd W = chol.matrixL().solve(B.transpose());
  return residual_ratio(A, W, 0.5 * (Q + Q.transpose()), P);
}

}  // namespace buckle::control
