#include "engine/model/beam_column_parameters.h"

#include <cmath>
#include <string>

#include "engine/model/invalid_parameter.h"

namespace buckle::model {
namespace {

// The physical ranges below are wide (every beam-column this model describes lies well inside)
// and keep the FE matrices' entries (E I / l^3, rho A l, the springs) far from overflow and
// underflow, so that a value outside is refused when the study is read instead of failing in
// a solver. lo = 0 allows 0 (a spring switched off), otherwise the range is lo <= value.
struct Range {
  double lo, hi;
  const char* unit;
  const char* what;
};

constexpr Range kLength{1e-3, 1e2, "m", "a beam-column's length"};
constexpr Range kExtensionLength{1e-4, 1e1, "m", "a support extension's length"};
constexpr Range kRadius{1e-5, 1.0, "m", "a cross-section's radius"};
constexpr Range kDensity{1e-6, 1e5, "kg/m3", "a density; down to 1e-6 for a part taken as massless"};
constexpr Range kModulus{1e5, 1e13, "Pa", "a solid's Young's modulus"};
constexpr Range kLateralSpring{0.0, 1e15, "N/m", "a lateral support stiffness"};
constexpr Range kRotationalSpring{0.0, 1e12, "N m/rad", "a rotational support stiffness"};
constexpr Range kDeflection{1e-9, 1.0, "m", "an admissible deflection"};
constexpr Range kImperfectionForce{0.0, 1e7, "N", "a lateral imperfection force"};

void require_in(const std::string& field, double value, const Range& r) {
  std::string range = "[";
  range.append(format_value(r.lo)).append(", ").append(format_value(r.hi)).append("] ");
  range.append(r.unit).append(" (").append(r.what).append(")");
  if (!std::isfinite(value)) throw InvalidParameter(field, format_value(value), "must be finite, in " + range);
  if (r.lo > 0.0 && value <= 0.0) throw InvalidParameter(field, format_value(value), "must be > 0, in " + range);
  if (value < 0.0) throw InvalidParameter(field, format_value(value), "must be >= 0, in " + range);
  if (value < r.lo || value > r.hi) throw InvalidParameter(field, format_value(value), "must be in " + range);
}

void validate_support(const std::string& prefix, const SupportParameters& s) {
  // A spring may be switched off (0) but never negative; require_held() below refuses the
  // combinations that leave the structure free (K_e singular).
  require_in(prefix + ".k_l_y", s.k_l_y, kLateralSpring);
  require_in(prefix + ".k_l_z", s.k_l_z, kLateralSpring);
  require_in(prefix + ".k_r_y", s.k_r_y, kRotationalSpring);
  require_in(prefix + ".k_r_z", s.k_r_z, kRotationalSpring);
  require_in(prefix + ".k_p_y", s.k_p_y, kLateralSpring);
  require_in(prefix + ".k_p_z", s.k_p_z, kLateralSpring);
}

// The elements of one bending plane form a connected chain with E I > 0, so K_e of the plane is
// positive definite exactly when the springs restrain both rigid-body motions u = a + b x: the
// translation needs one lateral spring (k_p or k_l, at x = -l_ext, 0, l_b, l_b + l_ext, all
// distinct), the rotation a second lateral spring or a rotational one. Otherwise every
// eigen solve and static solve of the model would fail, so refuse it here as bad input.
void require_held(const char* plane, const char* lateral, const char* rotational, double k_p_A,
                  double k_l_A, double k_l_B, double k_p_B, double k_r_A, double k_r_B) {
  const int laterals = (k_p_A > 0) + (k_l_A > 0) + (k_l_B > 0) + (k_p_B > 0);
  const int rotationals = (k_r_A > 0) + (k_r_B > 0);
  if (laterals == 0)
    throw InvalidParameter(std::string("model.support_A.k_l_") + lateral, format_value(k_l_A),
                           std::string("every lateral spring of the ") + plane +
                               " plane (k_l_" + lateral + ", k_p_" + lateral +
                               " of support_A and support_B) is 0: the beam-column is free to "
                               "translate (K_e singular)");
  if (laterals == 1 && rotationals == 0)
    throw InvalidParameter(std::string("model.support_A.k_r_") + rotational, format_value(k_r_A),
                           std::string("the ") + plane +
                               " plane has a single lateral spring and no rotational spring (k_r_" +
                               rotational + " of support_A and support_B are 0): the beam-column "
                               "is free to rotate about it (K_e singular)");
}

void require_ratio(const std::string& field, double value) {
  if (!std::isfinite(value)) throw InvalidParameter(field, format_value(value), "must be finite");
  if (value < 0.0 || value >= 1.0)
    throw InvalidParameter(field, format_value(value), "must be in [0, 1) (a damping ratio)");
}

}  // namespace

void BeamColumnParameters::validate() const {
  if (nodes < kMinNodes || nodes > kMaxNodes)
    throw InvalidParameter("model.nodes", std::to_string(nodes),
                           "must be between " + std::to_string(kMinNodes) + " and " +
                               std::to_string(kMaxNodes));
  if ((nodes - 3) % 2 != 0)
    throw InvalidParameter("model.nodes", std::to_string(nodes),
                           "must be odd so that a node sits at midspan (N - 3 even beam elements)");
  require_in("model.beam_length_m", beam_length_m, kLength);
  require_in("model.beam_radius_m", beam_radius_m, kRadius);
  require_in("model.beam_density_kg_per_m3", beam_density_kg_per_m3, kDensity);
  require_in("model.beam_youngs_modulus_Pa", beam_youngs_modulus_Pa, kModulus);
  require_in("model.extension_length_m", extension_length_m, kExtensionLength);
  require_in("model.extension_radius_m", extension_radius_m, kRadius);
  require_in("model.extension_density_kg_per_m3", extension_density_kg_per_m3, kDensity);
  require_in("model.extension_youngs_modulus_Pa", extension_youngs_modulus_Pa, kModulus);
  validate_support("model.support_A", support_A);
  validate_support("model.support_B", support_B);
  const SupportParameters& A = support_A;
  const SupportParameters& B = support_B;
  require_held("x-y", "y", "z", A.k_p_y, A.k_l_y, B.k_l_y, B.k_p_y, A.k_r_z, B.k_r_z);
  require_held("x-z", "z", "y", A.k_p_z, A.k_l_z, B.k_l_z, B.k_p_z, A.k_r_y, B.k_r_y);
  for (auto [field, x] : {std::pair{"model.gauge_1_position_m", gauge_1_position_m},
                          std::pair{"model.gauge_2_position_m", gauge_2_position_m}}) {
    if (!std::isfinite(x)) throw InvalidParameter(field, format_value(x), "must be finite");
    if (x <= 0.0 || x >= beam_length_m)
      throw InvalidParameter(field, format_value(x),
                             "must lie on the beam, strictly between 0 and beam_length_m = " +
                                 format_value(beam_length_m));
  }
  if (gauge_1_position_m == gauge_2_position_m)
    throw InvalidParameter("model.gauge_2_position_m", format_value(gauge_2_position_m),
                           "must differ from gauge_1_position_m");
  require_ratio("model.damping.zeta_1", damping.zeta_1);
  require_ratio("model.damping.zeta_2", damping.zeta_2);
  require_ratio("model.damping.zeta_higher", damping.zeta_higher);
  require_in("model.admissible_deflection_m", admissible_deflection_m, kDeflection);
}

void ImperfectionParameters::validate() const {
  require_in("imperfection.force_N", force_N, kImperfectionForce);
  if (!std::isfinite(angle_deg))
    throw InvalidParameter("imperfection.angle_deg", format_value(angle_deg), "must be finite");
}

}  // namespace buckle::model
