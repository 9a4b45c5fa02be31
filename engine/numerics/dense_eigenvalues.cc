#include "engine/numerics/dense_eigenvalues.h"
#include "engine/numerics/numerical_failure.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
void dgebal_(const char* job, const int* n, double* A, const int* lda, int* ilo, int* ihi, double* scale, int* info);
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* A, const int* lda, double* wr, double* wi,
            double* vl, const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork, int* info);
}

namespace buckle::simulate {
namespace {

void check(int info, const char* routine) {
  if (info != 0) throw numerics::NumericalFailure(std::string(routine) + " failed (info " + std::to_string(info) + ")");
}

int square_size(const Eigen::MatrixXd& A) {
  if (A.cols() != A.rows()) throw std::invalid_argument("dense_eigenvalues: the matrix is not square");
  return static_cast<int>(A.rows());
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
  const HessenbergForm form = hessenberg_form(std::move(A), ilo, ihi);
  if (!hessenberg_eigenvalues(form, wr, wi)) {
    full_dgeev(original, wr, wi);
  } else {
    // Eigenvalues that dgebal isolated by permutation (rows and columns outside ilo..ihi) are
    // diagonal entries of the permuted matrix; dlahqr computes only ilo..ihi (dhseqr copies
    // these as well).
    for (int i = 0; i < n; ++i)
      if (i + 1 < ilo || i + 1 > ihi) {
        wr(i) = form.packed(i, i);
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
  return eigenvalues_of(hessenberg_form(balanced(A, scale)), A);
}

Eigen::VectorXcd eigenvalues_of(const HessenbergForm& form, const Eigen::MatrixXd& A) {
  Eigen::VectorXd wr, wi;
  if (!hessenberg_eigenvalues(form, wr, wi)) full_dgeev(A, wr, wi);
  return as_complex(wr, wi);
}

}  // namespace buckle::simulate
