#pragma once
// Buckling of the ideal beam-column (eq. 25) and the static response of the imperfect one.
//
//   det(K_e - F_x K_g) = 0                     buckling loads, lowest = F_cr (paper: 3206 N)
//   (K_e - F_x K_g) r = b_imp,0 F_imp          static imperfect deflection (left side of eq. 2
//                                              at rest, u = 0)
// F_adm_static is the load at which the midspan deflection magnitude |(v, w)| of node n_c
// reaches the admissible deflection. Per plane the deflection b^T (K_e - F K_g)^-1 b F_imp
// grows monotonically in F on [0, F_cr) (its derivative is r^T K_g r >= 0), so the root is
// unique and found by bisection to a relative tolerance.

#include <Eigen/Dense>

#include "engine/model/fe_model.h"

namespace buckle::model {

// Lowest `count` buckling loads [N] of one plane (sparse shift-invert, numerics/sparse_eigen.h).
Eigen::VectorXd plane_buckling_loads_N(const PlaneModel& plane, int count);

// Lowest `count` buckling loads [N] of the full model, both planes merged and sorted (a
// symmetric model lists each load twice: the round beam has no preferred buckling plane).
Eigen::VectorXd buckling_loads_N(const FeModel& model, int count);

// F_cr [N]: the lowest buckling load of either plane.
double critical_load_N(const FeModel& model);

// Static displacement [4N] under axial load F and nodal load vector `load` [4N] (F < F_cr).
Eigen::VectorXd static_response(const FeModel& model, double axial_load_N,
                                const Eigen::VectorXd& load);

// Midspan deflection magnitude sqrt(v_c^2 + w_c^2) [m] of a displacement vector.
double midspan_deflection_m(const FeModel& model, const Eigen::VectorXd& r);

struct AdmissibleLoad {
  double F_N = 0;            // load at which |r_c| = admissible deflection
  bool reached = true;       // false: the deflection stays below it up to F_cr (F_imp = 0)
  int iterations = 0;
};

// F_adm_static for the model's admissible deflection, to |dF| <= rel_tol * F.
AdmissibleLoad admissible_static_load(const FeModel& model, const ImperfectionParameters& imp,
                                      double rel_tol = 1e-9);

}  // namespace buckle::model
