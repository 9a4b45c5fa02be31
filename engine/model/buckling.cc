#include "engine/model/buckling.h"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/numerics/sparse_eigen.h"
#include "engine/numerics/numerical_failure.h"

namespace buckle::model {

Eigen::VectorXd plane_buckling_loads_N(const PlaneModel& plane, int count) {
  return lowest_generalized_eigenpairs(plane.K_e, plane.K_g, count).values;
}

Eigen::VectorXd buckling_loads_N(const FeModel& model, int count) {
  std::vector<double> all;
  for (Plane p : {Plane::y, Plane::z}) {
    const Eigen::VectorXd loads = plane_buckling_loads_N(extract_plane(model, p), count);
    all.insert(all.end(), loads.data(), loads.data() + loads.size());
  }
  std::sort(all.begin(), all.end());
  return Eigen::Map<Eigen::VectorXd>(all.data(), count);
}

double critical_load_N(const FeModel& model) { return buckling_loads_N(model, 1)(0); }

Eigen::VectorXd static_response(const FeModel& model, double F, const Eigen::VectorXd& load) {
  const SparseMatrix K = model.K_e - F * model.K_g;
  Eigen::CholmodSimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt;
  ldlt.cholmod().print = 0;
  ldlt.compute(K);
  if (ldlt.info() != Eigen::Success)
    throw numerics::NumericalFailure("K_e - F K_g is singular at F = " + std::to_string(F) + " N");
  return ldlt.solve(load);
}

double midspan_deflection_m(const FeModel& model, const Eigen::VectorXd& r) {
  return std::hypot(r(dof_index(model.central_node, Dof::v)),
                    r(dof_index(model.central_node, Dof::w)));
}

AdmissibleLoad admissible_static_load(const FeModel& model, const ImperfectionParameters& imp,
                                      double rel_tol) {
  const double target = model.parameters.admissible_deflection_m;
  const Eigen::VectorXd load = model.imperfection_load(imp);
  const double F_cr = critical_load_N(model);
  AdmissibleLoad out;
  if (imp.force_N == 0.0) {
    out.F_N = F_cr;
    out.reached = false;
    return out;
  }
  auto deflection = [&](double F) { return midspan_deflection_m(model, static_response(model, F, load)); };
  double lo = 0.0, hi = F_cr;
  if (deflection(lo) >= target) {
    out.F_N = 0.0;
    return out;
  }
  // Bisection on the monotone deflection; hi = F_cr is never evaluated (singular there).
  while (hi - lo > rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    ++out.iterations;
    if (deflection(mid) < target)
      lo = mid;
    else
      hi = mid;
  }
  out.F_N = 0.5 * (lo + hi);
  return out;
}

}  // namespace buckle::model
