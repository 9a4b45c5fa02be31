#include "engine/numerics/inverse_iteration.h"

#include <cmath>

#include "engine/numerics/dense_eigenvalues.h"

namespace buckle::simulate {
namespace {

// How far a shift is put off an eigenvalue it may equal in floating point (relative).
const double kShiftOffset = std::ldexp(1.0, -40);

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> iterate(const HessenbergForm& form, std::complex<double> sigma) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const ShiftedHessenbergLU<Scalar> lu(form, sigma);
  Vector v = Vector::Ones(form.size());
  for (int k = 0; k < 2; ++k) v = lu.solve(Vector(v / v.norm()));
  return v / v.norm();
}

template <typename Scalar>
NearestEigenpair nearest(const HessenbergForm& form, std::complex<double> sigma, double bound, int rounds,
                         int steps_per_round) {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  NearestEigenpair out;
  Vector v = Vector::Ones(form.size()) / std::sqrt(static_cast<double>(form.size()));
  for (int round = 0; round < rounds && !out.converged; ++round) {
    const ShiftedHessenbergLU<Scalar> lu(form, sigma);
    for (int k = 0; k < steps_per_round; ++k) {
      ++out.steps;
      v = lu.solve(v);
      const double norm = v.norm();
      if (!(norm > 0) || !std::isfinite(norm)) {
        out.vector = v.template cast<std::complex<double>>();
        return out;
      }
      v /= norm;
      const Vector Hv = times_H(form, v);
      const Scalar z = v.dot(Hv);  // v^H H v (dot conjugates its first argument)
      out.value = std::complex<double>(z);
      out.residual = (Hv - z * v).norm();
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

NearestEigenpair eigenpair_near(const HessenbergForm& form, std::complex<double> sigma, double residual_bound,
                                int rounds, int steps_per_round) {
  if (sigma.imag() == 0.0) return nearest<double>(form, sigma, residual_bound, rounds, steps_per_round);
  return nearest<std::complex<double>>(form, sigma, residual_bound, rounds, steps_per_round);
}

NearestEigenpair eigenpair_near(const Eigen::MatrixXd& A, std::complex<double> sigma, double tolerance, int rounds,
                                int steps_per_round) {
  const HessenbergForm form = hessenberg_form(A);
  NearestEigenpair z = eigenpair_near(form, sigma, tolerance * form.norm_1, rounds, steps_per_round);
  z.vector = times_Q(form, z.vector);
  return z;
}

Eigen::VectorXcd eigenvector_for(const HessenbergForm& form, std::complex<double> lambda) {
  const std::complex<double> sigma =
      lambda == 0.0 ? std::complex<double>(kShiftOffset * form.norm_1) : lambda * (1.0 + kShiftOffset);
  if (sigma.imag() == 0.0) return iterate<double>(form, sigma).cast<std::complex<double>>();
  return iterate<std::complex<double>>(form, sigma);
}

Eigen::VectorXcd eigenvector_for(const Eigen::MatrixXd& A, std::complex<double> lambda) {
  // Balanced first: unbalanced, the Hessenberg form of a stability loop gave its critical
  // eigenvector's modal shares only to 7e-7 (tests/simulate/stability_test.cc asks for 1e-8).
  const Eigen::VectorXd scale = balancing_scale(A);
  const HessenbergForm form = hessenberg_form(balanced(A, scale));
  Eigen::VectorXcd v = scale.cast<std::complex<double>>().cwiseProduct(times_Q(form, eigenvector_for(form, lambda)));
  return v / v.norm();
}

}  // namespace buckle::simulate
