#include "engine/model/fe_model.h"

#include <cmath>
#include <numbers>

#include "engine/model/beam_element.h"

namespace buckle::model {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

void add_element(Triplets& t, int first_node, const Matrix8& E) {
  const int base = 4 * first_node;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      if (E(i, j) != 0.0) t.emplace_back(base + i, base + j, E(i, j));
}

void add_spring(Triplets& t, int node, Dof d, double k) {
  if (k != 0.0) t.emplace_back(dof_index(node, d), dof_index(node, d), k);
}

SparseMatrix from_triplets(int n, const Triplets& t) {
  SparseMatrix S(n, n);
  S.setFromTriplets(t.begin(), t.end());  // duplicates are summed
  S.makeCompressed();
  return S;
}

// Adds -r_b g''(x_s) for the gauge at x (measured from support A) to rows (row_y, row_z).
void add_gauge(Eigen::MatrixXd& C, int row_y, int row_z, double x, double l_el, double r_b,
               int beam_elements) {
  const double position = x / l_el;
  const double nearest = std::round(position);
  std::vector<std::pair<int, double>> pieces;  // (element, local s), weights averaged
  if (std::abs(position - nearest) < 1e-9 && nearest > 0 && nearest < beam_elements) {
    // On a node: curvature of cubic Hermite elements jumps there; use the mean of both sides.
    const int e = static_cast<int>(nearest);
    pieces = {{e - 1, l_el}, {e, 0.0}};
  } else {
    int e = static_cast<int>(std::floor(position));
    e = std::clamp(e, 0, beam_elements - 1);
    pieces = {{e, x - e * l_el}};
  }
  const double weight = 1.0 / static_cast<double>(pieces.size());
  for (auto [e, s] : pieces) {
    const RowVector4 g = planar_shape_second_derivative(l_el, s);
    const int node_a = 1 + e;  // beam element e runs from node index 1 + e to 2 + e
    const int node_b = node_a + 1;
    // eps_y = -r_b v'' with (v, phi_z = v'); eps_z = -r_b w'' with (w, phi_y = -w').
    C(row_y, dof_index(node_a, Dof::v)) += -r_b * g(0) * weight;
    C(row_y, dof_index(node_a, Dof::phi_z)) += -r_b * g(1) * weight;
    C(row_y, dof_index(node_b, Dof::v)) += -r_b * g(2) * weight;
    C(row_y, dof_index(node_b, Dof::phi_z)) += -r_b * g(3) * weight;
    C(row_z, dof_index(node_a, Dof::w)) += -r_b * g(0) * weight;
    C(row_z, dof_index(node_a, Dof::phi_y)) += r_b * g(1) * weight;
    C(row_z, dof_index(node_b, Dof::w)) += -r_b * g(2) * weight;
    C(row_z, dof_index(node_b, Dof::phi_y)) += r_b * g(3) * weight;
  }
}

}  // namespace

Eigen::VectorXd FeModel::imperfection_load(const ImperfectionParameters& imp) const {
  const double theta = imp.angle_deg * std::numbers::pi / 180.0;
  return imp.force_N * (std::cos(theta) * b_imp_y + std::sin(theta) * b_imp_z);
}

FeModel assemble_fe_model(const BeamColumnParameters& p) {
  p.validate();
  FeModel m;
  m.parameters = p;
  m.nodes = p.nodes;
  m.dofs = 4 * p.nodes;
  const int N = p.nodes;
  const int beam_elements = N - 3;
  const double l_el = p.beam_length_m / beam_elements;
  m.beam_element_length_m = l_el;
  m.central_node = 1 + beam_elements / 2;

  m.node_x_m.resize(N);
  m.node_x_m[0] = -p.extension_length_m;
  for (int k = 1; k <= N - 2; ++k) m.node_x_m[k] = (k - 1) * l_el;
  m.node_x_m[N - 2] = p.beam_length_m;
  m.node_x_m[N - 1] = p.beam_length_m + p.extension_length_m;

  const CircularSection beam{p.beam_youngs_modulus_Pa, p.beam_density_kg_per_m3, p.beam_radius_m};
  const CircularSection ext{p.extension_youngs_modulus_Pa, p.extension_density_kg_per_m3,
                            p.extension_radius_m};

  Triplets tm, tk, tg;
  const Matrix8 M_ext = element_mass(p.extension_length_m, ext);
  const Matrix8 K_ext = element_elastic_stiffness(p.extension_length_m, ext);
  add_element(tm, 0, M_ext);
  add_element(tk, 0, K_ext);
  add_element(tm, N - 2, M_ext);
  add_element(tk, N - 2, K_ext);
  const Matrix8 M_b = element_mass(l_el, beam);
  const Matrix8 K_b = element_elastic_stiffness(l_el, beam);
  const Matrix8 G_b = element_geometric_stiffness(l_el);
  for (int e = 0; e < beam_elements; ++e) {
    add_element(tm, 1 + e, M_b);
    add_element(tk, 1 + e, K_b);
    add_element(tg, 1 + e, G_b);
  }
  // Piezo stacks at the extension ends (nodes 1 and N), springs at the supports (2 and N-1).
  for (auto [node, s] : {std::pair{0, &p.support_A}, std::pair{N - 1, &p.support_B}}) {
    add_spring(tk, node, Dof::v, s->k_p_y);
    add_spring(tk, node, Dof::w, s->k_p_z);
  }
  for (auto [node, s] : {std::pair{1, &p.support_A}, std::pair{N - 2, &p.support_B}}) {
    add_spring(tk, node, Dof::v, s->k_l_y);
    add_spring(tk, node, Dof::w, s->k_l_z);
    add_spring(tk, node, Dof::phi_y, s->k_r_y);
    add_spring(tk, node, Dof::phi_z, s->k_r_z);
  }
  m.M = from_triplets(m.dofs, tm);
  m.K_e = from_triplets(m.dofs, tk);
  m.K_g = from_triplets(m.dofs, tg);

  m.B_0 = Eigen::MatrixXd::Zero(m.dofs, 4);
  m.B_0(dof_index(0, Dof::v), 0) = 1.0;
  m.B_0(dof_index(0, Dof::w), 1) = 1.0;
  m.B_0(dof_index(N - 1, Dof::v), 2) = 1.0;
  m.B_0(dof_index(N - 1, Dof::w), 3) = 1.0;

  m.b_imp_y = Eigen::VectorXd::Zero(m.dofs);
  m.b_imp_z = Eigen::VectorXd::Zero(m.dofs);
  m.b_imp_y(dof_index(m.central_node, Dof::v)) = 1.0;
  m.b_imp_z(dof_index(m.central_node, Dof::w)) = 1.0;

  m.C_0 = Eigen::MatrixXd::Zero(4, m.dofs);
  add_gauge(m.C_0, 0, 1, p.gauge_1_position_m, l_el, p.beam_radius_m, beam_elements);
  add_gauge(m.C_0, 2, 3, p.gauge_2_position_m, l_el, p.beam_radius_m, beam_elements);
  return m;
}

PlaneModel extract_plane(const FeModel& m, Plane plane) {
  PlaneModel pm;
  pm.plane = plane;
  const Dof lateral = plane == Plane::y ? Dof::v : Dof::w;
  const Dof rotation = plane == Plane::y ? Dof::phi_z : Dof::phi_y;
  const int n = 2 * m.nodes;
  const double rotation_sign = plane == Plane::y ? 1.0 : -1.0;  // theta = -phi_y in z
  pm.dofs.resize(n);
  pm.sign.resize(n);
  std::vector<int> local(m.dofs, -1);
  for (int k = 0; k < m.nodes; ++k) {
    pm.dofs[2 * k] = dof_index(k, lateral);
    pm.dofs[2 * k + 1] = dof_index(k, rotation);
    pm.sign[2 * k] = 1.0;
    pm.sign[2 * k + 1] = rotation_sign;
  }
  for (int i = 0; i < n; ++i) local[pm.dofs[i]] = i;
  pm.central_lateral = 2 * m.central_node;

  auto restrict = [&](const SparseMatrix& S) {
    Triplets t;
    for (int col = 0; col < S.outerSize(); ++col)
      for (SparseMatrix::InnerIterator it(S, col); it; ++it) {
        const int r = local[it.row()], c = local[it.col()];
        if (r >= 0 && c >= 0) t.emplace_back(r, c, pm.sign[r] * pm.sign[c] * it.value());
      }
    return from_triplets(n, t);
  };
  pm.M = restrict(m.M);
  pm.K_e = restrict(m.K_e);
  pm.K_g = restrict(m.K_g);

  const int col_A = plane == Plane::y ? 0 : 1;
  const int row_1 = plane == Plane::y ? 0 : 1;
  pm.B = Eigen::MatrixXd::Zero(n, 2);
  pm.C = Eigen::MatrixXd::Zero(2, n);
  pm.b_imp = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd& b = plane == Plane::y ? m.b_imp_y : m.b_imp_z;
  for (int i = 0; i < n; ++i) {
    const double s = pm.sign[i];
    pm.B(i, 0) = s * m.B_0(pm.dofs[i], col_A);
    pm.B(i, 1) = s * m.B_0(pm.dofs[i], col_A + 2);
    pm.C(0, i) = s * m.C_0(row_1, pm.dofs[i]);
    pm.C(1, i) = s * m.C_0(row_1 + 2, pm.dofs[i]);
    pm.b_imp(i) = s * b(pm.dofs[i]);
  }
  return pm;
}

}  // namespace buckle::model
