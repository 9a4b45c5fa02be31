#include "engine/numerics/hessenberg.h"
#include "engine/numerics/numerical_failure.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

extern "C" {
void dgehrd_(const int* n, const int* ilo, const int* ihi, double* A, const int* lda, double* tau, double* work,
             const int* lwork, int* info);
void dlahqr_(const int* wantt, const int* wantz, const int* n, const int* ilo, const int* ihi, double* H,
             const int* ldh, double* wr, double* wi, const int* iloz, const int* ihiz, double* Z, const int* ldz,
             int* info);
void dormhr_(const char* side, const char* trans, const int* m, const int* n, const int* ilo, const int* ihi,
             const double* A, const int* lda, const double* tau, double* C, const int* ldc, double* work,
             const int* lwork, int* info);
}

namespace buckle::simulate {
namespace {

void check(int info, const char* routine) {
  if (info != 0) throw numerics::NumericalFailure(std::string(routine) + " failed (info " + std::to_string(info) + ")");
}

// Workspace for dgehrd and dormhr: n x block size (64 covers LAPACK's default block size).
std::vector<double>& workspace(int n) {
  thread_local std::vector<double> work;
  work.resize(std::max<size_t>(work.size(), static_cast<size_t>(64) * std::max(n, 2)));
  return work;
}

}  // namespace

Eigen::MatrixXd HessenbergForm::hessenberg() const {
  Eigen::MatrixXd H = packed;
  for (int j = 0; j < size(); ++j)
    for (int i = j + 2; i < size(); ++i) H(i, j) = 0.0;
  return H;
}

HessenbergForm hessenberg_form(Eigen::MatrixXd B, int ilo, int ihi) {
  if (B.rows() != B.cols()) throw std::invalid_argument("hessenberg_form: the matrix is not square");
  HessenbergForm f;
  const int n = static_cast<int>(B.rows());
  f.ilo = ilo;
  f.ihi = ihi < 0 ? n : ihi;
  f.norm_1 = n == 0 ? 0.0 : B.cwiseAbs().colwise().sum().maxCoeff();
  f.tau = Eigen::VectorXd::Zero(std::max(1, n - 1));
  if (n > 0) {
    std::vector<double>& work = workspace(n);
    const int lwork = static_cast<int>(work.size());
    int info = 0;
    dgehrd_(&n, &f.ilo, &f.ihi, B.data(), &n, f.tau.data(), work.data(), &lwork, &info);
    check(info, "dgehrd");
  }
  f.packed = std::move(B);
  return f;
}

bool hessenberg_eigenvalues(const HessenbergForm& f, Eigen::VectorXd& wr, Eigen::VectorXd& wi) {
  const int n = f.size();
  wr.setZero(n);
  wi.setZero(n);
  if (n == 0) return true;
  thread_local Eigen::MatrixXd H;
  H = f.packed;  // dlahqr overwrites it (and clears the reflectors below the subdiagonal)
  const int wantt = 0, wantz = 0, one = 1;
  double dummy = 0;
  int info = 0;
  dlahqr_(&wantt, &wantz, &n, &f.ilo, &f.ihi, H.data(), &n, wr.data(), wi.data(), &one, &one, &dummy, &one, &info);
  return info == 0;
}

Eigen::VectorXcd times_Q(const HessenbergForm& f, const Eigen::VectorXcd& x) {
  const int n = f.size();
  if (x.size() != n) throw std::invalid_argument("times_Q: the vector does not match the matrix");
  if (n == 0) return x;
  Eigen::MatrixXd C(n, 2);
  C.col(0) = x.real();
  C.col(1) = x.imag();
  // dormhr (through dormqr) writes into A while it works and restores it: a copy keeps the form
  // const and safe to share.
  const Eigen::MatrixXd A = f.packed;
  std::vector<double>& work = workspace(n);
  const int lwork = static_cast<int>(work.size()), two = 2;
  int info = 0;
  dormhr_("L", "N", &n, &two, &f.ilo, &f.ihi, A.data(), &n, f.tau.data(), C.data(), &n, work.data(), &lwork, &info);
  check(info, "dormhr");
  Eigen::VectorXcd y(n);
  y.real() = C.col(0);
  y.imag() = C.col(1);
  return y;
}

Eigen::VectorXd times_H(const HessenbergForm& f, const Eigen::VectorXd& x) {
  const int n = f.size();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) {
    const int rows = std::min(j + 2, n);
    y.head(rows) += f.packed.col(j).head(rows) * x(j);
  }
  return y;
}

Eigen::VectorXcd times_H(const HessenbergForm& f, const Eigen::VectorXcd& x) {
  // H is real: its real and imaginary parts separately, in real arithmetic.
  Eigen::VectorXcd y(x.size());
  y.real() = times_H(f, Eigen::VectorXd(x.real()));
  y.imag() = times_H(f, Eigen::VectorXd(x.imag()));
  return y;
}

template <typename Scalar>
ShiftedHessenbergLU<Scalar>::ShiftedHessenbergLU(const HessenbergForm& f, std::complex<double> sigma) {
  const int n = f.size();
  U_.setZero(n, n);
  for (int j = 0; j < n; ++j) {
    const int rows = std::min(j + 2, n);
    U_.col(j).head(rows) = f.packed.col(j).head(rows).template cast<Scalar>();
  }
  if constexpr (std::is_same_v<Scalar, double>) {
    U_.diagonal().array() -= sigma.real();
  } else {
    U_.diagonal().array() -= sigma;
  }
  multiplier_.assign(std::max(0, n - 1), Scalar(0));
  swapped_.assign(std::max(0, n - 1), 0);
  for (int k = 0; k + 1 < n; ++k) {
    const int width = n - k;
    if (std::abs(U_(k + 1, k)) > std::abs(U_(k, k))) {
      U_.row(k).tail(width).swap(U_.row(k + 1).tail(width));
      swapped_[k] = 1;
    }
    if (U_(k + 1, k) != Scalar(0)) {  // then U(k, k) != 0 too: it is the larger of the two
      const Scalar l = U_(k + 1, k) / U_(k, k);
      multiplier_[k] = l;
      U_.row(k + 1).tail(width - 1) -= l * U_.row(k).tail(width - 1);
      U_(k + 1, k) = Scalar(0);
    }
  }
  // dlaein's guard: an exactly singular factor gets a pivot of rounding size times ||B||_1.
  const double tiny = std::max(f.norm_1, std::numeric_limits<double>::min()) * std::numeric_limits<double>::epsilon();
  for (int k = 0; k < n; ++k)
    if (U_(k, k) == Scalar(0)) U_(k, k) = Scalar(tiny);
}

template <typename Scalar>
typename ShiftedHessenbergLU<Scalar>::Vector ShiftedHessenbergLU<Scalar>::solve(Vector b) const {
  const int n = static_cast<int>(U_.rows());
  for (int k = 0; k + 1 < n; ++k) {
    if (swapped_[k]) std::swap(b(k), b(k + 1));
    b(k + 1) -= multiplier_[k] * b(k);
  }
  U_.template triangularView<Eigen::Upper>().solveInPlace(b);
  return b;
}

template class ShiftedHessenbergLU<double>;
template class ShiftedHessenbergLU<std::complex<double>>;

}  // namespace buckle::simulate
