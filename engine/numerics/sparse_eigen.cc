#include "engine/numerics/sparse_eigen.h"
#include "engine/numerics/numerical_failure.h"

#include <Eigen/CholmodSupport>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsSolver.h>
#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace buckle::model {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The "B operator" of Spectra's regular-inverse mode for a symmetric positive definite K:
// K^-1 v by CHOLMOD, K v.
class CholmodInverse {
 public:
  using Scalar = double;
  explicit CholmodInverse(const SparseMatrix& K) : K_(K) {
    llt_.cholmod().print = 0;  // failures are reported by the exception below, not on stderr
    llt_.compute(K);
    if (llt_.info() != Eigen::Success)
      throw numerics::NumericalFailure(
          "matrix is not positive definite (for K_e: the supports leave the structure free)");
  }
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void solve(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, K_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, K_.rows());
    y = llt_.solve(x);
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, K_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, K_.rows());
    y.noalias() = K_.selfadjointView<Eigen::Lower>() * x;
  }

 private:
  const SparseMatrix& K_;
  Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower> llt_;
};

GeneralizedEigenpairs normalise(Eigen::VectorXd mu, Eigen::MatrixXd x,
                                const auto& B_times, int count) {
  // mu descending -> lambda = 1/mu ascending; normalise x^T B x = 1; sign by the convention.
  std::vector<int> order(mu.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return mu(a) > mu(b); });
  GeneralizedEigenpairs out;
  out.values.resize(count);
  out.vectors.resize(x.rows(), count);
  for (int j = 0; j < count; ++j) {
    const int i = order[j];
    if (!(mu(i) > 0.0)) throw numerics::NumericalFailure("fewer finite eigenvalues than requested");
    out.values(j) = 1.0 / mu(i);
    Eigen::VectorXd v = x.col(i);
    const double norm2 = v.dot(B_times(v));
    v /= std::sqrt(norm2);
    apply_sign_convention(v);
    out.vectors.col(j) = v;
  }
  return out;
}

}  // namespace

// Spectra reports a failed inner decomposition (e.g. "TridiagEigen: eigen decomposition
// failed" on non-finite entries) as std::runtime_error: a NumericalFailure of these numbers.
template <class Solver>
void spectra_compute(Solver& solver, double tolerance) {
  try {
    solver.compute(Spectra::SortRule::LargestAlge, 1000, tolerance);
  } catch (const numerics::NumericalFailure&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw numerics::NumericalFailure(std::string("Lanczos eigensolver: ") + e.what());
  }
}

void apply_sign_convention(Eigen::Ref<Eigen::VectorXd> x) {
  double s = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) s += static_cast<double>(i + 1) * x(i);
  if (s < 0) x = -x;
}

GeneralizedEigenpairs lowest_generalized_eigenpairs(const SparseMatrix& K, const SparseMatrix& B,
                                                     int count) {
  const int n = static_cast<int>(K.rows());
  if (count < 1 || count >= n) throw std::invalid_argument("eigenpair count out of range");
  CholmodInverse K_inverse(K);
  Spectra::SparseSymMatProd<double> B_op(B);
  const int ncv = std::min(n, std::max(2 * count + 1, 20));
  Spectra::SymGEigsSolver<Spectra::SparseSymMatProd<double>, CholmodInverse,
                          Spectra::GEigsMode::RegularInverse>
      solver(B_op, K_inverse, count, ncv);
  solver.init();
  spectra_compute(solver, 1e-12);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw numerics::NumericalFailure("Lanczos iteration did not converge");
  return normalise(solver.eigenvalues(), solver.eigenvectors(),
                   [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
                     return B.selfadjointView<Eigen::Lower>() * v;
                   },
                   count);
}

double largest_generalized_eigenvalue(const SparseMatrix& A, const SparseMatrix& B) {
  const int n = static_cast<int>(A.rows());
  CholmodInverse B_inverse(B);
  Spectra::SparseSymMatProd<double> A_op(A);
  Spectra::SymGEigsSolver<Spectra::SparseSymMatProd<double>, CholmodInverse,
                          Spectra::GEigsMode::RegularInverse>
      solver(A_op, B_inverse, 1, std::min(n, 20));
  solver.init();
  spectra_compute(solver, 1e-10);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw numerics::NumericalFailure("Lanczos iteration for the largest eigenvalue did not converge");
  return solver.eigenvalues()(0);
}

GeneralizedEigenpairs lowest_generalized_eigenpairs_dense(const Eigen::MatrixXd& K,
                                                           const Eigen::MatrixXd& B, int count) {
  const int n = static_cast<int>(K.rows());
  if (count < 1 || count >= n) throw std::invalid_argument("eigenpair count out of range");
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success)
    throw numerics::NumericalFailure("stiffness matrix is not positive definite");
  // B x = mu K x  ->  (L^-1 B L^-T) y = mu y, x = L^-T y.
  const Eigen::MatrixXd L_inv_B = llt.matrixL().solve(B);
  const Eigen::MatrixXd S = llt.matrixL().solve(L_inv_B.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()));
  const Eigen::MatrixXd x = llt.matrixU().solve(es.eigenvectors());
  return normalise(es.eigenvalues(), x,
                   [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return B * v; }, count);
}

}  // namespace buckle::model
