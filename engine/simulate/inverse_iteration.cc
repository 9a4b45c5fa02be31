#include "engine/simulate/inverse_iteration.h"

#include <cmath>
#include <type_traits>

namespace buckle::simulate {
namespace {

// How far a shift is put off an eigenvalue it may equal in floating point (relative).
const double kShiftOffset = std::ldexp(1.0, -40);

// A - sigma I in Scalar arithmetic (double: sigma's real part).
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> shifted_by(const Eigen::MatrixXd& A, std::complex<double> sigma) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> shifted = A.cast<Scalar>();
  if constexpr (std::is_same_v<Scalar, double>) {
    shifted.diagonal().array() -= sigma.real();
  } else {
    shifted.diagonal().array() -= sigma;
  }
  return shifted;
}

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> iterate(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& shifted) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Eigen::PartialPivLU<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>> lu(shifted);
  Vector v = Vector::Ones(shifted.rows());
  for (int k = 0; k < 2; ++k) v = lu.solve(Vector(v / v.norm()));
  return v / v.norm();
}

template <typename Scalar>
NearestEigenpair nearest(const Eigen::MatrixXd& A, std::complex<double> sigma, double tolerance, int rounds,
                         int steps_per_round) {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const double bound = tolerance * A.cwiseAbs().colwise().sum().maxCoeff();
  // A v for the real A without a complex copy of A.
  auto times_A = [&A](const Vector& x) -> Vector {
    if constexpr (std::is_same_v<Scalar, double>) {
      return A * x;
    } else {
      const Eigen::VectorXd re = A * x.real(), im = A * x.imag();
      return re.cast<Scalar>() + Scalar(0, 1) * im.cast<Scalar>();
    }
  };
  NearestEigenpair out;
  Vector v = Vector::Ones(A.rows()) / std::sqrt(static_cast<double>(A.rows()));
  for (int round = 0; round < rounds && !out.converged; ++round) {
    Matrix shifted = shifted_by<Scalar>(A, sigma);
    const Eigen::PartialPivLU<Eigen::Ref<Matrix>> lu(shifted);  // in place
    for (int k = 0; k < steps_per_round; ++k) {
      ++out.steps;
      v = lu.solve(v);
      const double norm = v.norm();
      if (!(norm > 0) || !std::isfinite(norm)) {
        out.vector = v.template cast<std::complex<double>>();
        return out;
      }
      v /= norm;
      const Vector Av = times_A(v);
      const Scalar z = v.dot(Av);  // v^H A v (dot conjugates its first argument)
      out.value = std::complex<double>(z);
      out.residual = (Av - z * v).norm();
      if (out.residual <= bound) {
        out.converged = true;
        break;
      }
    }
    // Next round: the Rayleigh quotient as the shift, just off it so the factor stays regular.
    sigma = out.value * (1.0 + kShiftOffset);
  }
  out.vector = v.template cast<std::complex<double>>();
  return out;
}

}  // namespace

NearestEigenpair eigenpair_near(const Eigen::MatrixXd& A, std::complex<double> sigma, double tolerance, int rounds,
                                int steps_per_round) {
  if (sigma.imag() == 0.0) return nearest<double>(A, sigma, tolerance, rounds, steps_per_round);
  return nearest<std::complex<double>>(A, sigma, tolerance, rounds, steps_per_round);
}

Eigen::VectorXcd eigenvector_for(const Eigen::MatrixXd& A, std::complex<double> lambda) {
  const std::complex<double> sigma =
      lambda == 0.0 ? std::complex<double>(kShiftOffset * A.cwiseAbs().colwise().sum().maxCoeff())
                    : lambda * (1.0 + kShiftOffset);
  if (sigma.imag() == 0.0) return iterate<double>(shifted_by<double>(A, sigma)).cast<std::complex<double>>();
  return iterate<std::complex<double>>(shifted_by<std::complex<double>>(A, sigma));
}

}  // namespace buckle::simulate
