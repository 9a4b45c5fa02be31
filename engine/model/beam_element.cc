#include "engine/model/beam_element.h"

#include <numbers>

namespace buckle::model {

double CircularSection::area_m2() const { return std::numbers::pi * radius_m * radius_m; }
double CircularSection::second_moment_m4() const {
  const double r2 = radius_m * radius_m;
  return std::numbers::pi * r2 * r2 / 4.0;
}
double CircularSection::bending_stiffness_N_m2() const {
  return youngs_modulus_Pa * second_moment_m4();
}

Matrix4 planar_mass(double l, double m) {
  Matrix4 M;
  M << 156, 22 * l, 54, -13 * l,           //
      22 * l, 4 * l * l, 13 * l, -3 * l * l,  //
      54, 13 * l, 156, -22 * l,               //
      -13 * l, -3 * l * l, -22 * l, 4 * l * l;
  return M * (m * l / 420.0);
}

Matrix4 planar_elastic_stiffness(double l, double EI) {
  Matrix4 K;
  K << 12, 6 * l, -12, 6 * l,              //
      6 * l, 4 * l * l, -6 * l, 2 * l * l,  //
      -12, -6 * l, 12, -6 * l,              //
      6 * l, 2 * l * l, -6 * l, 4 * l * l;
  return K * (EI / (l * l * l));
}

Matrix4 planar_geometric_stiffness(double l) {
  Matrix4 G;
  G << 6.0 / 5.0, l / 10.0, -6.0 / 5.0, l / 10.0,                  //
      l / 10.0, 2.0 * l * l / 15.0, -l / 10.0, -l * l / 30.0,       //
      -6.0 / 5.0, -l / 10.0, 6.0 / 5.0, -l / 10.0,                  //
      l / 10.0, -l * l / 30.0, -l / 10.0, 2.0 * l * l / 15.0;
  return G / l;
}

RowVector4 planar_shape_second_derivative(double l, double s) {
  const double xi = s / l;
  RowVector4 g;
  g << (-6.0 + 12.0 * xi) / (l * l), (-4.0 + 6.0 * xi) / l, (6.0 - 12.0 * xi) / (l * l),
      (-2.0 + 6.0 * xi) / l;
  return g;
}

Matrix8 embed_planar(const Matrix4& P) {
  // Planar DOF k (u_a, theta_a, u_b, theta_b) -> 8x8 index for each plane, with sign.
  constexpr int y_index[4] = {0, 3, 4, 7};  // v_a, phi_z,a, v_b, phi_z,b
  constexpr int z_index[4] = {1, 2, 5, 6};  // w_a, phi_y,a, w_b, phi_y,b
  constexpr double z_sign[4] = {1.0, -1.0, 1.0, -1.0};  // phi_y = -dw/dx
  Matrix8 E = Matrix8::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      E(y_index[i], y_index[j]) = P(i, j);
      E(z_index[i], z_index[j]) = z_sign[i] * z_sign[j] * P(i, j);
    }
  return E;
}

Matrix8 element_mass(double l, const CircularSection& s) {
  return embed_planar(planar_mass(l, s.density_kg_per_m3 * s.area_m2()));
}

Matrix8 element_elastic_stiffness(double l, const CircularSection& s) {
  return embed_planar(planar_elastic_stiffness(l, s.bending_stiffness_N_m2()));
}

Matrix8 element_geometric_stiffness(double l) { return embed_planar(planar_geometric_stiffness(l)); }

}  // namespace buckle::model
