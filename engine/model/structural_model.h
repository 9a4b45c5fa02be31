#pragma once
// The assembled FE model together with what every dynamic analysis needs: the two bending
// planes in canonical coordinates and their dense damping matrices. The same struct serves as
// the *design* model (what the controller is designed on) and the *truth* model (what the
// simulation integrates); docs/ARCHITECTURE.md#truth-and-design-models.

#include <Eigen/Dense>
#include <array>

#include "engine/model/fe_model.h"

namespace buckle::model {

struct StructuralModel {
  FeModel fe;
  std::array<PlaneModel, 2> planes;         // index static_cast<int>(Plane)
  std::array<Eigen::MatrixXd, 2> damping;   // dense [2N x 2N] per plane (damping.h)
  double F_cr_N = 0;                        // lowest buckling load of either plane
  bool planes_identical = false;            // y and z matrices bit-identical (symmetric supports)
};

// Assembles, extracts both planes and builds the damping matrices. Throws InvalidParameter
// (bad parameters, refused Rayleigh fit).
StructuralModel build_structural_model(const BeamColumnParameters& parameters);

}  // namespace buckle::model
