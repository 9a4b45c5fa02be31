#pragma once
// Assembled FE model of the beam-column with piezo-elastic supports (paper §2.2, eq. 2-6).
//
// Discretisation (Fig. 2b), nodes numbered 1..N in the paper and 0..N-1 here:
//   node 1   (index 0)     end of extension A, x = -l_ext; piezo stack stiffness k_p, force u_A
//   node 2   (index 1)     support A, x = 0; springs k_l (lateral) and k_r (rotational)
//   nodes 2..N-1           on the beam, N - 3 equal elements of length l_b / (N - 3)
//   node N-1 (index N-2)   support B, x = l_b; springs k_l, k_r; the axial load F_x acts here
//   node N   (index N-1)   end of extension B, x = l_b + l_ext; k_p, force u_B
// Each extension is one element. All springs connect a DOF to the ground.
//
// Geometric stiffness: F_x enters at support B (x = l_b) and is reacted at support A (x = 0),
// so only the N - 3 beam elements carry the compressive force and K_g; the extensions lie
// outside the axial load path and get no K_g. This reproduces F_cr = 3206 N (eq. 25).
//
// DOF order (eq. 3): r = [v_1, w_1, phi_y,1, phi_z,1, ..., v_N, w_N, phi_y,N, phi_z,N], 4N DOFs.
// Units: M [kg, kg m, kg m^2], K_e [N/m, N, N m], K_g [1/m, 1, m] (per newton of F_x),
// B_0 [-] (force to nodal load), C_0 [strain per m or per rad].

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

#include "engine/model/beam_column_parameters.h"

namespace buckle::model {

using SparseMatrix = Eigen::SparseMatrix<double>;

enum class Dof : int { v = 0, w = 1, phi_y = 2, phi_z = 3 };
enum class Plane : int { y = 0, z = 1 };  // y: (v, phi_z), bending in x-y; z: (w, phi_y)

inline int dof_index(int node, Dof d) { return 4 * node + static_cast<int>(d); }

struct FeModel {
  BeamColumnParameters parameters;
  int nodes = 0;                  // N
  int dofs = 0;                   // 4N
  int central_node = 0;           // index of n_c (paper: node 18 of 35) at x = l_b / 2
  double beam_element_length_m = 0;
  std::vector<double> node_x_m;   // x coordinate of every node (support A at x = 0)

  SparseMatrix M;                 // [4N x 4N] mass
  SparseMatrix K_e;               // [4N x 4N] elastic stiffness incl. k_p, k_l, k_r
  SparseMatrix K_g;               // [4N x 4N] geometric stiffness per unit compressive F_x
  Eigen::MatrixXd B_0;            // [4N x 4] u = [F_ay,A, F_az,A, F_ay,B, F_az,B] (eq. 4)
  Eigen::VectorXd b_imp_y;        // [4N] unit imperfection force along +y at n_c
  Eigen::VectorXd b_imp_z;        // [4N] unit imperfection force along +z at n_c
  Eigen::MatrixXd C_0;            // [4 x 4N] y = [eps_y(x_s1), eps_z(x_s1), eps_y(x_s2), eps_z(x_s2)]

  // b_imp,0 F_imp of eq. (2) for a force of magnitude F at angle theta (from +y towards +z).
  Eigen::VectorXd imperfection_load(const ImperfectionParameters& imp) const;
};

// Validates the parameters (InvalidParameter) and assembles the sparse matrices.
FeModel assemble_fe_model(const BeamColumnParameters& parameters);

// One bending plane in canonical planar coordinates (u, theta = du/dx) per node, node order:
//   Plane::y: u = v, theta = +phi_z;   Plane::z: u = w, theta = -phi_y   (sign[] below)
// so that both planes have the same equations and a symmetric model gives bit-identical plane
// matrices. The planes share no matrix entry (the model has no y-z coupling), so analysing or
// simulating them separately is exact. Full-model DOF i of plane-local index k is dofs[k], with
// r_full(dofs[k]) = sign[k] * r_plane(k).
struct PlaneModel {
  Plane plane = Plane::y;
  std::vector<int> dofs;      // [2N] indices into the full DOF vector
  std::vector<double> sign;   // [2N] +1, or -1 for phi_y of the z plane
  int central_lateral = 0;    // plane-local index of the lateral DOF of n_c
  SparseMatrix M, K_e, K_g;   // [2N x 2N]
  Eigen::MatrixXd B;          // [2N x 2] forces at support A (col 0) and B (col 1)
  Eigen::VectorXd b_imp;      // [2N] unit imperfection force in this plane's direction
  Eigen::MatrixXd C;          // [2 x 2N] strains at x_s1 (row 0) and x_s2 (row 1)
};

PlaneModel extract_plane(const FeModel& model, Plane plane);

}  // namespace buckle::model
