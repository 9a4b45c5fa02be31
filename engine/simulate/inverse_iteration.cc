#include "engine/simulate/inverse_iteration.h"

#include <cmath>

namespace buckle::simulate {
namespace {

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> iterate(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& shifted) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Eigen::PartialPivLU<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>> lu(shifted);
  Vector v = Vector::Ones(shifted.rows());
  for (int k = 0; k < 2; ++k) v = lu.solve(Vector(v / v.norm()));
  return v / v.norm();
}

}  // namespace

Eigen::VectorXcd eigenvector_for(const Eigen::MatrixXd& A, std::complex<double> lambda) {
  const double relative = std::ldexp(1.0, -40);
  const std::complex<double> sigma =
      lambda == 0.0 ? std::complex<double>(relative * A.cwiseAbs().colwise().sum().maxCoeff())
                    : lambda * (1.0 + relative);
  if (sigma.imag() == 0.0) {
    Eigen::MatrixXd shifted = A;
    shifted.diagonal().array() -= sigma.real();
    return iterate<double>(shifted).cast<std::complex<double>>();
  }
  Eigen::MatrixXcd shifted = A.cast<std::complex<double>>();
  shifted.diagonal().array() -= sigma;
  return iterate<std::complex<double>>(shifted);
}

}  // namespace buckle::simulate
