#pragma once
// Parameter sets and closed-form quantities shared by the tests of engine/model.
//
// The closed-form cases switch the piezo-elastic supports into classical boundary conditions:
//   pinned-pinned    k_p = 0, k_r = 0, k_l large: the extensions hang free (no load, no spring
//                    at their far end), so they transmit neither force nor moment;
//   clamped-clamped  k_p = 0, k_r large, k_l large.
// Why "large" is harmless for the symmetric buckling mode: lateral equilibrium of the whole
// structure, t^T (K_e - F K_g) x = sum of spring forces = 0 (t = rigid translation, which
// K_e,el and K_g,el annihilate), together with the mode's symmetry about midspan, forces the
// support displacements to zero, so k_l drops out of the first buckling load exactly. Only
// k_r (clamped case) and k_l in dynamics (the pinned reaction moves the support by R/k_l)
// leave an O(EI/(k l)) resp. O(EI/(k l^3)) model error; each test derives its tolerance
// from that.

#include <cmath>
#include <numbers>

#include "engine/model/beam_column_parameters.h"

namespace buckle::test {

inline model::BeamColumnParameters paper_parameters(int nodes = 35) {
  model::BeamColumnParameters p;
  p.nodes = nodes;
  return p;
}

inline void set_supports(model::BeamColumnParameters& p, double k_l, double k_r, double k_p) {
  for (model::SupportParameters* s : {&p.support_A, &p.support_B}) {
    s->k_l_y = s->k_l_z = k_l;
    s->k_r_y = s->k_r_z = k_r;
    s->k_p_y = s->k_p_z = k_p;
  }
}

inline model::BeamColumnParameters pinned_parameters(int nodes, double k_l) {
  model::BeamColumnParameters p = paper_parameters(nodes);
  set_supports(p, k_l, 0.0, 0.0);
  return p;
}

inline model::BeamColumnParameters clamped_parameters(int nodes, double k_l, double k_r) {
  model::BeamColumnParameters p = paper_parameters(nodes);
  set_supports(p, k_l, k_r, 0.0);
  return p;
}

// E I of the beam-column [N m^2] and rho A [kg/m], computed here from Table 1 independently of
// CircularSection.
inline double beam_EI(const model::BeamColumnParameters& p) {
  return p.beam_youngs_modulus_Pa * std::numbers::pi * std::pow(p.beam_radius_m, 4) / 4.0;
}
inline double beam_rho_A(const model::BeamColumnParameters& p) {
  return p.beam_density_kg_per_m3 * std::numbers::pi * p.beam_radius_m * p.beam_radius_m;
}

// Machine epsilon, for round-off tolerances.
inline constexpr double kEps = 2.220446049250313e-16;

}  // namespace buckle::test
