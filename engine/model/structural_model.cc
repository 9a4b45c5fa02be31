#include "engine/model/structural_model.h"

#include "engine/model/buckling.h"
#include "engine/model/damping.h"

namespace buckle::model {
namespace {

bool same(const SparseMatrix& a, const SparseMatrix& b) {
  return a.nonZeros() == b.nonZeros() && Eigen::MatrixXd(a) == Eigen::MatrixXd(b);
}

}  // namespace

StructuralModel build_structural_model(const BeamColumnParameters& parameters) {
  StructuralModel s;
  s.fe = assemble_fe_model(parameters);
  for (Plane p : {Plane::y, Plane::z}) s.planes[static_cast<int>(p)] = extract_plane(s.fe, p);
  const PlaneModel& y = s.planes[0];
  const PlaneModel& z = s.planes[1];
  s.planes_identical = same(y.M, z.M) && same(y.K_e, z.K_e) && same(y.K_g, z.K_g) && y.B == z.B &&
                       y.C == z.C && y.b_imp == z.b_imp;
  s.damping[0] = damping_matrix(y, parameters.damping);
  s.damping[1] = s.planes_identical ? s.damping[0] : damping_matrix(z, parameters.damping);
  s.F_cr_N = critical_load_N(s.fe);
  return s;
}

}  // namespace buckle::model
