#include "engine/simulate/dense_eigenvalues.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
void dgebal_(const char* job, const int* n, double* A, const int* lda, int* ilo, int* ihi, double* scale, int* info);
void dgehrd_(const int* n, const int* ilo, const int* ihi, double* A, const int* lda, double* tau, double* work,
             const int* lwork, int* info);
void dlahqr_(const int* wantt, const int* wantz, const int* n, const int* ilo, const int* ihi, double* H,
             const int* ldh, double* wr, double* wi, const int* iloz, const int* ihiz, double* Z, const int* ldz,
             int* info);
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* A, const int* lda, double* wr, double* wi,
            double* vl, const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork, int* info);
}

namespace buckle::simulate {
namespace {

void check(int info, const char* routine) {
  if (info != 0) throw std::runtime_error(std::string(routine) + " failed (info " + std::to_string(info) + ")");
}

int square_size(const Eigen::MatrixXd& A) {
  if (A.cols() != A.rows()) throw std::invalid_argument("dense_eigenvalues: the matrix is not square");
  return static_cast<int>(A.rows());
}

// The eigenvalues of H (already balanced, rows and columns outside ilo..ihi isolated) by
// dgehrd + dlahqr; false if dlahqr did not converge. H is overwritten.
bool hessenberg_qr(Eigen::MatrixXd& H, int ilo, int ihi, Eigen::VectorXd& wr, Eigen::VectorXd& wi) {
  const int n = static_cast<int>(H.rows());
  thread_local std::vector<double> work, tau;
  const int lwork = 64 * n;  // dgehrd's blocked reduction: n x block size
  work.resize(std::max<size_t>(work.size(), lwork));
  tau.resize(std::max(1, n - 1));
  int info = 0;
  dgehrd_(&n, &ilo, &ihi, H.data(), &n, tau.data(), work.data(), &lwork, &info);
  check(info, "dgehrd");
  const int wantt = 0, wantz = 0, one = 1;
  double dummy = 0;
  dlahqr_(&wantt, &wantz, &n, &ilo, &ihi, H.data(), &n, wr.data(), wi.data(), &one, &one, &dummy, &one, &info);
  return info == 0;
}

// The whole of dgeev (multishift QR), the fallback should dlahqr fail.
void full_dgeev(Eigen::MatrixXd A, Eigen::VectorXd& wr, Eigen::VectorXd& wi) {
  const int n = static_cast<int>(A.rows());
  const int lwork = 64 * n, one = 1;
  std::vector<double> work(lwork);
  double dummy = 0;
  int info = 0;
  dgeev_("N", "N", &n, A.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one, work.data(), &lwork, &info);
  check(info, "dgeev");
}

Eigen::VectorXcd as_complex(const Eigen::VectorXd& wr, const Eigen::VectorXd& wi) {
  Eigen::VectorXcd ev(wr.size());
  for (Eigen::Index i = 0; i < wr.size(); ++i) ev(i) = {wr(i), wi(i)};
  return ev;
}

}  // namespace

Eigen::VectorXcd dense_eigenvalues(Eigen::MatrixXd A) {
  const int n = square_size(A);
  if (n == 0) return Eigen::VectorXcd(0);
  const Eigen::MatrixXd original = A;
  Eigen::VectorXd wr(n), wi(n), scale(n);
  int ilo = 1, ihi = n, info = 0;
  dgebal_("B", &n, A.data(), &n, &ilo, &ihi, scale.data(), &info);
  check(info, "dgebal");
  if (!hessenberg_qr(A, ilo, ihi, wr, wi)) {
    full_dgeev(original, wr, wi);
  } else {
    // Eigenvalues that dgebal isolated by permutation (rows and columns outside ilo..ihi) are
    // diagonal entries of the permuted matrix; dlahqr computes only ilo..ihi (dhseqr copies
    // these as well).
    for (int i = 0; i < n; ++i)
      if (i + 1 < ilo || i + 1 > ihi) {
        wr(i) = A(i, i);
        wi(i) = 0.0;
      }
  }
  return as_complex(wr, wi);
}

Eigen::VectorXd balancing_scale(Eigen::MatrixXd A) {
  const int n = square_size(A);
  Eigen::VectorXd scale(n);
  if (n == 0) return scale;
  int ilo = 1, ihi = n, info = 0;
  dgebal_("S", &n, A.data(), &n, &ilo, &ihi, scale.data(), &info);
  check(info, "dgebal");
  return scale;
}

Eigen::MatrixXd balanced(const Eigen::MatrixXd& A, const Eigen::VectorXd& scale) {
  return scale.cwiseInverse().asDiagonal() * A * scale.asDiagonal();
}

Eigen::VectorXcd dense_eigenvalues(const Eigen::MatrixXd& A, const Eigen::VectorXd& scale) {
  const int n = square_size(A);
  if (scale.size() != n) throw std::invalid_argument("dense_eigenvalues: the scaling does not match the matrix");
  if (n == 0) return Eigen::VectorXcd(0);
  Eigen::MatrixXd H = balanced(A, scale);
  Eigen::VectorXd wr(n), wi(n);
  if (!hessenberg_qr(H, 1, n, wr, wi)) full_dgeev(A, wr, wi);
  return as_complex(wr, wi);
}

}  // namespace buckle::simulate
