#include "engine/control/lqr_controller.h"

#include <Eigen/SVD>
#include <sstream>
#include <string>

#include "engine/control/design_failure.h"
#include "engine/control/measurement.h"

namespace buckle::control {
namespace {

void require_plane_blocks(const Gain& G) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 12; ++c)
      if ((r % 2) != (c % 2) && G(r, c) != 0.0)
        throw DesignFailure("the controller gain couples the y and z planes (G(" + std::to_string(r) + ", " +
                            std::to_string(c) + ") != 0), which the per-plane law cannot represent");
}

struct Sections {
  FirstOrderSection differentiator, integrator, lowpass;
  bool integral = false, has_lowpass = false;
};

Sections sections(const ControllerParameters& p, TimeDomain domain) {
  Sections s;
  const bool discrete = domain == TimeDomain::discrete;
  s.integral = p.kind == ControllerKind::integral_lqr;
  s.has_lowpass = p.command_lowpass_Hz > 0;
  s.differentiator = discrete ? highpass_differentiator_discrete(p.highpass_cutoff_Hz, p.sample_rate_Hz)
                              : highpass_differentiator_continuous(p.highpass_cutoff_Hz);
  s.integrator = discrete ? integrator_discrete(p.sample_rate_Hz) : integrator_continuous();
  if (s.has_lowpass)
    s.lowpass = discrete ? lowpass_discrete(p.command_lowpass_Hz, p.sample_rate_Hz)
                         : lowpass_continuous(p.command_lowpass_Hz);
  return s;
}

// A bank of first-order sections, one per channel: states, inputs and outputs channel by
// channel (diagonal A, B, C, D), starting at their steady state (`steady`) or at rest.
LinearBlock section_bank(const FirstOrderSection& f, int channels, TimeDomain domain, bool steady) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(channels, channels);
  LinearBlock b;
  b.A = f.a * I;
  b.B = f.b * I;
  b.C = f.c * I;
  b.D = f.d * I;
  // Steady state for a constant input: b in / (1 - a) (discrete), -b in / a (continuous).
  const bool discrete = domain == TimeDomain::discrete;
  b.S = (steady ? (discrete ? f.b : -f.b) : 0.0) * I;
  b.s = Eigen::VectorXd::Constant(channels, !steady ? 1.0 : discrete ? 1.0 - f.a : f.a);
  return b;
}

// Block 1: the gauge filters, y -> z = [y; dy/dt; (integral y)], states [w_1 w_2 (s_1 s_2)]:
// the proportional channel passes y, the differentiator and integrator channels are the
// sections' outputs.
LinearBlock gauge_filters(const Sections& s, TimeDomain domain) {
  const LinearBlock d = section_bank(s.differentiator, 2, domain, /*steady=*/true);
  const int n = s.integral ? 4 : 2, outputs = s.integral ? 6 : 4;
  LinearBlock b;
  b.A = Eigen::MatrixXd::Zero(n, n);
  b.B = Eigen::MatrixXd::Zero(n, 2);
  b.C = Eigen::MatrixXd::Zero(outputs, n);
  b.D = Eigen::MatrixXd::Zero(outputs, 2);
  b.S = Eigen::MatrixXd::Zero(n, 2);
  b.s = Eigen::VectorXd::Ones(n);
  b.D.topRows(2).setIdentity();
  b.A.topLeftCorner(2, 2) = d.A;
  b.B.topRows(2) = d.B;
  b.C.block(2, 0, 2, 2) = d.C;
  b.D.middleRows(2, 2) = d.D;
  b.S.topRows(2) = d.S;
  b.s.head(2) = d.s;
  if (s.integral) {
    const LinearBlock i = section_bank(s.integrator, 2, domain, /*steady=*/false);
    b.A.bottomRightCorner(2, 2) = i.A;
    b.B.bottomRows(2) = i.B;
    b.C.block(4, 2, 2, 2) = i.C;
    b.D.bottomRows(2) = i.D;
  }
  return b;
}

// Block 2: u_c = -G_p z, no states; z in block 1's order, i.e. G's columns p, p + 2 of each
// of its [y | dy/dt | integral y] groups (the integral group only with integral action).
LinearBlock gain(const Gain& G, int p, bool integral) {
  const int groups = integral ? 3 : 2;
  LinearBlock b;
  b.A.resize(0, 0);
  b.B.resize(0, 2 * groups);
  b.C.resize(2, 0);
  b.S.resize(0, 2 * groups);
  b.s.resize(0);
  b.D.resize(2, 2 * groups);
  const int rows[2] = {p, p + 2};
  for (int r = 0; r < 2; ++r)
    for (int g = 0; g < groups; ++g)
      for (int c = 0; c < 2; ++c) b.D(r, 2 * g + c) = -G(rows[r], 4 * g + rows[c]);
  return b;
}

PlaneLaw plane_law(const Gain& G, int p, const Sections& s, TimeDomain domain) {
  PlaneLaw law;
  law.blocks.push_back(gauge_filters(s, domain));
  law.blocks.push_back(gain(G, p, s.integral));
  if (s.has_lowpass) law.blocks.push_back(section_bank(s.lowpass, 2, domain, /*steady=*/false));
  return law;
}

}  // namespace

LinearController lqr_controller(const Gain& G, const ControllerParameters& p, TimeDomain domain, double F) {
  require_plane_blocks(G);
  const Sections s = sections(p, domain);
  LinearController c;
  c.domain = domain;
  c.load_N = F;
  for (int plane = 0; plane < 2; ++plane) c.planes[plane] = plane_law(G, plane, s, domain);
  return c;
}

void design_lqr_point(SchedulePoint& s, const DesignPlant&, const ControllerParameters& p) {
  const double F = s.load_N;
  const Eigen::JacobiSVD<Matrix4> svd(s.reduced.C_strain);
  const auto& sv = svd.singularValues();
  s.modal_filter_condition = sv(0) / sv(3);
  // Singular to the accuracy C_0 Phi is known with: the mode shapes come from a Lanczos solver
  // converged to ~1e-11 relative (a placement that is exactly singular by symmetry, gauges at
  // the curvature nodes of mode 2, gives sv(3) / sv(0) = 5e-12, not 0), so anything below
  // 1e-8 (cond > 1e8) cannot be told from singular.
  if (!(sv(3) > 1e-8 * sv(0)))
    throw DesignFailure(
        "the strain gauges cannot tell the two modes apart: C_0 Phi is singular (condition " +
        std::to_string(s.modal_filter_condition) +
        "); move model.gauge_1_position_m / gauge_2_position_m off the nodes of mode 2");
  s.modal_filter = s.reduced.C_strain.inverse();
  s.design = design_lqr(s.reduced, F, p);
  if (!s.design.ok()) {
    std::ostringstream m;
    m << "LQR design at F = " << F << " N failed (" << to_string(s.design.care.status)
      << "): " << s.design.care.message;
    throw DesignFailure(m.str());
  }
  for (int b = 0; b < 3; ++b)
    s.strain_gain.middleCols<4>(4 * b) = s.design.K.middleCols<4>(4 * b) * s.modal_filter;
  s.discrete = lqr_controller(s.strain_gain, p, TimeDomain::discrete, F);
  s.continuous = lqr_controller(s.strain_gain, p, TimeDomain::continuous, F);
}

}  // namespace buckle::control
