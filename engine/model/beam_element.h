#pragma once
// Euler-Bernoulli beam element with cubic Hermite shape functions (paper §2.2, eq. 1; Przemieniecki
// 1968, Petyt 2010). Element of length l between local nodes a and b.
//
// Sign conventions (Fig. 2a, right-handed x, y, z):
//   x-y plane: lateral v, rotation phi_z = +dv/dx   (rotation about +z lifts +y)
//   x-z plane: lateral w, rotation phi_y = -dw/dx   (rotation about +y lowers +z)
// In the 8 x 8 matrices the DOF order per node is (v, w, phi_y, phi_z) as in eq. (3), so the
// element DOF vector is [v_a, w_a, phi_y,a, phi_z,a, v_b, w_b, phi_y,b, phi_z,b]. The z plane
// uses the same planar matrices with the rotation entries sign-flipped, which reproduces the
// signs of eq. (1) (e.g. K_g,el(1,4) = +l/10 but K_g,el(2,3) = -l/10).
//
// Planar matrices act on (u_a, theta_a, u_b, theta_b) with theta = du/dx:
//   M_el   = rho A l / 420 [156 22l 54 -13l; 22l 4l^2 13l -3l^2; 54 13l 156 -22l; -13l -3l^2 -22l 4l^2]
//   K_e,el = E I / l^3   [12 6l -12 6l; 6l 4l^2 -6l 2l^2; -12 -6l 12 -6l; 6l 2l^2 -6l 4l^2]
//   K_g,el = 1 / l       [6/5 l/10 -6/5 l/10; l/10 2l^2/15 -l/10 -l^2/30; ...]   (eq. 1, per unit
//            compressive axial force; the element geometric stiffness is F_x K_g,el)
// Units: l [m], E [Pa], I [m^4], rho [kg/m^3], A [m^2]; M_el in kg (kg m, kg m^2), K_e,el in N/m
// (N, N m), K_g,el in 1/m (1, m).

#include <Eigen/Dense>

namespace buckle::model {

using Matrix4 = Eigen::Matrix<double, 4, 4>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;
using RowVector4 = Eigen::Matrix<double, 1, 4>;

struct CircularSection {
  double youngs_modulus_Pa;
  double density_kg_per_m3;
  double radius_m;
  double area_m2() const;                 // pi r^2
  double second_moment_m4() const;        // pi r^4 / 4
  double bending_stiffness_N_m2() const;  // E I
};

Matrix4 planar_mass(double length_m, double mass_per_length_kg_per_m);
Matrix4 planar_elastic_stiffness(double length_m, double bending_stiffness_N_m2);
Matrix4 planar_geometric_stiffness(double length_m);

// Second derivatives d^2/dx^2 of the four planar Hermite shape functions at local coordinate
// s in [0, l], in the order (u_a, theta_a, u_b, theta_b): [1/m^2, 1/m, 1/m^2, 1/m].
RowVector4 planar_shape_second_derivative(double length_m, double s_m);

// 8 x 8 element matrices in the DOF order of eq. (3) built from the planar ones.
Matrix8 element_mass(double length_m, const CircularSection& section);
Matrix8 element_elastic_stiffness(double length_m, const CircularSection& section);
Matrix8 element_geometric_stiffness(double length_m);  // eq. (1)

// Embeds a planar 4 x 4 matrix into the 8 x 8 DOF order (both planes, with the z-plane
// rotation sign flip described above).
Matrix8 embed_planar(const Matrix4& planar);

}  // namespace buckle::model
