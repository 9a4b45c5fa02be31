#include "engine/model/modal_analysis.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/numerics/sparse_eigen.h"
#include "engine/numerics/numerical_failure.h"

namespace buckle::model {

PlaneModes plane_modes(const PlaneModel& plane, int count, double F) {
  const SparseMatrix K = plane.K_e - F * plane.K_g;
  const GeneralizedEigenpairs e = lowest_generalized_eigenpairs(K, plane.M, count);
  return {e.values.cwiseSqrt(), e.vectors};
}

PlaneModes plane_modes_dense(const PlaneModel& plane, double F) {
  const Eigen::MatrixXd K = Eigen::MatrixXd(plane.K_e) - F * Eigen::MatrixXd(plane.K_g);
  const Eigen::MatrixXd M(plane.M);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  if (es.info() != Eigen::Success || !(es.eigenvalues()(0) > 0.0))
    throw numerics::NumericalFailure("K_e - F K_g is not positive definite at F = " + std::to_string(F) +
                             " N");
  PlaneModes out{es.eigenvalues().cwiseSqrt(), es.eigenvectors()};
  for (int j = 0; j < out.shapes.cols(); ++j) apply_sign_convention(out.shapes.col(j));
  return out;
}

Eigen::VectorXd natural_frequencies_Hz(const FeModel& model, int count) {
  std::vector<double> all;
  for (Plane p : {Plane::y, Plane::z}) {
    const PlaneModel plane = extract_plane(model, p);
    const PlaneModes modes = plane_modes(plane, count);
    for (int j = 0; j < count; ++j) all.push_back(modes.omega_rad_per_s(j) / (2 * std::numbers::pi));
  }
  std::sort(all.begin(), all.end());
  return Eigen::Map<Eigen::VectorXd>(all.data(), count);
}

double highest_omega_rad_per_s(const PlaneModel& plane) {
  return std::sqrt(largest_generalized_eigenvalue(plane.K_e, plane.M));
}

}  // namespace buckle::model
