#pragma once
// Reduced modal model of the ideal beam-column for controller design (paper §3.1, eq. 9-15).
//
//   r ~ Phi q_m,  q_m = [q_1y, q_1z, q_2y, q_2z]                       (eq. 9-11)
//   Phi = [r_1y, r_1z, r_2y, r_2z]  [4N x 4], mass-normalised: Phi^T M Phi = I   (eq. 12)
//   K~_e = Phi^T K_e Phi, K~_g = Phi^T K_g Phi, D~ = Phi^T D Phi        [4 x 4]   (eq. 12)
//   A_m(F) = [0 I; -(K~_e - F K~_g) -D~],  B_m = [0; Phi^T B_0],  C_m = [C_0 Phi 0]  (eq. 14)
//
// Modal basis: the first two bending modes per plane of (K_e - F_b K_g, M). The paper uses the
// unloaded structure, F_b = 0; a loaded basis (F_b > 0) moves the reduced model's own critical
// load F_cr,reduced (lowest eigenvalue of (K~_e, K~_g)) towards the FE model's F_cr: with
// F_b = 0 the two-mode model overestimates it (3291 N against 3206 N for Table 1), so a
// controller designed on it believes the beam stable where it is not.
//
// Sign convention: mode j (j = 1, 2) of each plane is signed so that its lateral displacements
// on the beam nodes correlate positively with sin(j pi x / l_b); mode 1 thus bows towards +y
// (+z), and mode 2 is positive on the half of the beam next to support A.
//
// Units: q [sqrt(kg) m]; K~_e [1/s^2]; K~_g [1/(N s^2)] so that F K~_g is in 1/s^2; D~ [1/s];
// B_m [1/sqrt(kg)]; C_m [strain / (sqrt(kg) m)].

#include <Eigen/Dense>
#include <array>

#include "engine/model/fe_model.h"
#include "engine/model/structural_model.h"

namespace buckle::control {

using Matrix4 = Eigen::Matrix<double, 4, 4>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;
using Matrix84 = Eigen::Matrix<double, 8, 4>;
using Matrix48 = Eigen::Matrix<double, 4, 8>;

// The controller is designed on a StructuralModel built from the *design* parameters
// (nominal unless a study says otherwise).
using DesignPlant = model::StructuralModel;

struct ModalBasis {
  double load_N = 0;                               // F_b
  std::array<Eigen::MatrixXd, 2> plane_shapes;     // [2N x 2] per plane, modes 1 and 2
  Eigen::MatrixXd Phi;                             // [4N x 4] eq. (11) order
};

// Modes of (K_e - F_b K_g, M); throws InvalidParameter on controller.modal_basis.load_N if
// F_b is not below the design model's F_cr.
ModalBasis compute_modal_basis(const DesignPlant& plant, double basis_load_N);

struct ReducedModel {
  double basis_load_N = 0;
  Matrix4 K_e, K_g, D;  // eq. (12), modal mass = I
  Matrix4 B_force;      // Phi^T B_0: modal force per support force, rows q_m, cols u (eq. 4)
  Matrix4 C_strain;     // C_0 Phi: strain per modal coordinate, rows y (eq. 6), cols q_m
  double F_cr_reduced_N = 0;  // lowest eigenvalue of (K~_e, K~_g)

  Matrix8 A(double axial_load_N) const;  // A_m(F_x) of eq. (14)
  Matrix84 B() const;                    // B_m
  Matrix48 C() const;                    // C_m
};

ReducedModel reduce(const DesignPlant& plant, const ModalBasis& basis);

// Index of modal coordinate (mode j = 0, 1; plane) in q_m (eq. 9): 2 j + plane.
inline int modal_index(int mode, model::Plane plane) { return 2 * mode + static_cast<int>(plane); }

}  // namespace buckle::control
