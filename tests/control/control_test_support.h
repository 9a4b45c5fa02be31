#pragma once
// Shared fixtures of the controller tests (tests/control/*_test.cc): the paper's design model
// (Table 1 defaults, N = 35), built once per test binary, and small helpers.

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <memory>

#include "engine/control/controller_parameters.h"
#include "engine/control/modal_model.h"
#include "engine/model/beam_column_parameters.h"
#include "engine/model/structural_model.h"
#include "tests/support/balancing.h"

namespace buckle::control::test_support {

// The paper model with every default (what `buckle design` uses without a study file).
inline std::shared_ptr<const DesignPlant> paper_plant() {
  static const std::shared_ptr<const DesignPlant> plant =
      std::make_shared<const DesignPlant>(model::build_structural_model(model::BeamColumnParameters{}));
  return plant;
}

// The reduced model of the paper plant on the unloaded modal basis (the default), built once.
inline const ReducedModel& unloaded_reduced() {
  static const ReducedModel r = reduce(*paper_plant(), compute_modal_basis(*paper_plant(), 0.0));
  return r;
}

// Plane of modal coordinate / state j (eq. 17 order: q1y q1z q2y q2z, rates, integrals) and of
// input i (eq. 4 order: F_yA F_zA F_yB F_zB): 0 = y, 1 = z.
inline int plane_of_state(int j) { return j % 2; }
inline int plane_of_input(int i) { return i % 2; }

using ::buckle::test::balanced;  // tests/support/balancing.h

// Eigenvalues of a real square matrix (balanced first).
inline Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& X) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(balanced(X), false);
  return es.eigenvalues();
}

inline double max_real_part(const Eigen::VectorXcd& v) { return v.real().maxCoeff(); }

}  // namespace buckle::control::test_support
