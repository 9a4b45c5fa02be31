#pragma once
// Physical parameters of the beam-column with piezo-elastic supports
// (Schaeffner & Platz 2016, Table 1 and §2.1). All values in SI units.
//
// Support stiffness naming follows the paper's symbols, per support (A at x = 0, B at x = l_b)
// and per direction:
//   k_l_y, k_l_z  lateral spring stiffness [N/m] on the lateral DOF v (y) resp. w (z)
//   k_r_y, k_r_z  rotational spring stiffness [N m/rad] on the rotation DOF phi_y resp. phi_z
//                 (paper: k_{phi_y}, k_{phi_z}); note phi_y belongs to bending in the x-z plane
//                 (w) and phi_z to bending in the x-y plane (v)
//   k_p_y, k_p_z  lateral stiffness of the piezo stack actuators [N/m] on v resp. w at the
//                 extension end (node 1 for A, node N for B)
// The paper uses one value each: k_r = 192.4 N m/rad, k_l = 30e6 N/m, k_p = 22e6 N/m.
// Any spring may be 0 (switched off) as long as the structure stays held (validate()).
// k_p = 0 is meaningful: the actuator force still acts at the extension end, as from an
// actuator without stiffness of its own (a voice coil rather than a piezo stack); the support
// is then held by k_l and k_r alone.
// validate() also refuses values outside wide physical ranges (beam_column_parameters.cc),
// which keep the FE matrices away from overflow and underflow.

#include <string>

#include "engine/model/field_visitor.h"

namespace buckle::model {

struct SupportParameters {
  double k_l_y = 30.0e6;   // N/m
  double k_l_z = 30.0e6;   // N/m
  double k_r_y = 192.4;    // N m/rad
  double k_r_z = 192.4;    // N m/rad
  double k_p_y = 22.0e6;   // N/m
  double k_p_z = 22.0e6;   // N/m

  template <class Visitor>
  void visit(Visitor& v) {
    v.number("k_l_y", k_l_y, "N/m", "lateral spring stiffness, y direction (v)");
    v.number("k_l_z", k_l_z, "N/m", "lateral spring stiffness, z direction (w)");
    v.number("k_r_y", k_r_y, "N m/rad", "rotational spring stiffness on phi_y (x-z bending), the paper's k_phi_y");
    v.number("k_r_z", k_r_z, "N m/rad", "rotational spring stiffness on phi_z (x-y bending), the paper's k_phi_z");
    v.number("k_p_y", k_p_y, "N/m", "piezo stack lateral stiffness, y direction");
    v.number("k_p_z", k_p_z, "N/m", "piezo stack lateral stiffness, z direction");
  }
};

// How the damping matrix D of eq. (2) is built (see damping.h).
enum class DampingModel {
  modal,     // D = M Phi diag(2 zeta_j omega_j) Phi^T M with zeta_1, zeta_2, zeta_higher
  rayleigh,  // D = alpha M + beta K_e fitted to zeta_1, zeta_2 (the paper's choice)
};

struct DampingParameters {
  DampingModel model = DampingModel::modal;
  double zeta_1 = 15.0e-3;        // -, first bending mode (Table 1)
  double zeta_2 = 4.5e-3;         // -, second bending mode (Table 1)
  double zeta_higher = 4.5e-3;    // -, modal model: every mode above the second
  bool allow_negative = false;    // Rayleigh only: accept a fit that gives modes zeta < 0

  template <class Visitor>
  void visit(Visitor& v) {
    v.choice("model", model, {{"modal", DampingModel::modal}, {"rayleigh", DampingModel::rayleigh}},
             "damping matrix model");
    v.number("zeta_1", zeta_1, "1", "modal damping ratio of the first bending mode");
    v.number("zeta_2", zeta_2, "1", "modal damping ratio of the second bending mode");
    v.number("zeta_higher", zeta_higher, "1", "modal model: damping ratio of every higher mode");
    v.flag("allow_negative", allow_negative,
           "Rayleigh model: accept a fit that gives some modes negative damping");
  }
};

struct BeamColumnParameters {
  // Beam-column, aluminium EN AW-7075 (Table 1).
  double beam_length_m = 400.0e-3;
  double beam_radius_m = 4.0e-3;
  double beam_density_kg_per_m3 = 2789.0;
  double beam_youngs_modulus_Pa = 75.8e9;
  // Axial extensions, hardened steel 1.2312 (Table 1).
  double extension_length_m = 7.5e-3;
  double extension_radius_m = 6.0e-3;
  double extension_density_kg_per_m3 = 7810.0;
  double extension_youngs_modulus_Pa = 210.0e9;
  // Piezo-elastic supports.
  SupportParameters support_A;
  SupportParameters support_B;
  // Strain gauge positions x_s1, x_s2 measured from support A (Table 1).
  double gauge_1_position_m = 148.0e-3;
  double gauge_2_position_m = 252.0e-3;
  // Discretisation (Fig. 2b): N nodes, N - 3 equal beam elements, one element per extension.
  int nodes = 35;
  // Damping (Table 1 ratios).
  DampingParameters damping;
  // Failure criterion: admissible midspan deflection magnitude (paper §4.2: 0.5 mm).
  double admissible_deflection_m = 0.5e-3;

  // Bounds on the node count: N >= 7 (odd) puts at least four elements on the beam so that a
  // central node exists; N <= kMaxNodes keeps the dense per-plane matrices of the simulation
  // (2N x 2N) well inside memory. Checked before anything is allocated.
  static constexpr int kMinNodes = 7;
  static constexpr int kMaxNodes = 4001;

  // Throws InvalidParameter naming the field and value for any non-physical value.
  void validate() const;

  template <class Visitor>
  void visit(Visitor& v) {
    v.integer("nodes", nodes, "1", "number of FE nodes N (N - 3 beam elements)");
    v.number("beam_length_m", beam_length_m, "m", "beam-column length l_b");
    v.number("beam_radius_m", beam_radius_m, "m", "beam-column radius r_b");
    v.number("beam_density_kg_per_m3", beam_density_kg_per_m3, "kg/m^3", "beam-column density");
    v.number("beam_youngs_modulus_Pa", beam_youngs_modulus_Pa, "Pa", "beam-column Young's modulus");
    v.number("extension_length_m", extension_length_m, "m", "axial extension length l_ext");
    v.number("extension_radius_m", extension_radius_m, "m", "axial extension radius r_ext");
    v.number("extension_density_kg_per_m3", extension_density_kg_per_m3, "kg/m^3",
             "axial extension density");
    v.number("extension_youngs_modulus_Pa", extension_youngs_modulus_Pa, "Pa",
             "axial extension Young's modulus");
    v.number("gauge_1_position_m", gauge_1_position_m, "m", "strain gauge position x_s1");
    v.number("gauge_2_position_m", gauge_2_position_m, "m", "strain gauge position x_s2");
    v.number("admissible_deflection_m", admissible_deflection_m, "m",
             "admissible midspan deflection magnitude");
    v.table("support_A", [&](auto& sub) { support_A.visit(sub); });
    v.table("support_B", [&](auto& sub) { support_B.visit(sub); });
    v.table("damping", [&](auto& sub) { damping.visit(sub); });
  }
};

// Constant lateral imperfection force F_imp at angle theta_imp (paper §2.1), measured from the
// y axis towards the z axis: F_y = F cos(theta), F_z = F sin(theta).
struct ImperfectionParameters {
  double force_N = 2.0;
  double angle_deg = 234.0;

  void validate() const;

  template <class Visitor>
  void visit(Visitor& v) {
    v.number("force_N", force_N, "N", "imperfection force magnitude F_imp");
    v.number("angle_deg", angle_deg, "degree", "imperfection force angle from +y towards +z");
  }
};

}  // namespace buckle::model
