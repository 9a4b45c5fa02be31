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

}  // namespace

Eigen::VectorXcd dense_eigenvalues(Eigen::MatrixXd A) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n) throw std::invalid_argument("dense_eigenvalues: the matrix is not square");
  Eigen::VectorXcd ev(n);
  if (n == 0) return ev;
  const Eigen::MatrixXd original = A;
  thread_local std::vector<double> work, scale, tau;
  const int lwork = 64 * n;  // dgehrd's blocked reduction: n x block size
  work.resize(std::max<size_t>(work.size(), lwork));
  scale.resize(n);
  tau.resize(std::max(1, n - 1));
  Eigen::VectorXd wr(n), wi(n);
  int ilo = 1, ihi = n, info = 0;
  dgebal_("B", &n, A.data(), &n, &ilo, &ihi, scale.data(), &info);
  check(info, "dgebal");
  dgehrd_(&n, &ilo, &ihi, A.data(), &n, tau.data(), work.data(), &lwork, &info);
  check(info, "dgehrd");
  const int wantt = 0, wantz = 0, one = 1;
  double dummy = 0;
  dlahqr_(&wantt, &wantz, &n, &ilo, &ihi, A.data(), &n, wr.data(), wi.data(), &one, &one, &dummy, &one, &info);
  if (info != 0) {  // not converged: the whole of dgeev (multishift QR)
    A = original;
    dgeev_("N", "N", &n, A.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one, work.data(), &lwork, &info);
    check(info, "dgeev");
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
  for (int i = 0; i < n; ++i) ev(i) = {wr(i), wi(i)};
  return ev;
}

}  // namespace buckle::simulate
