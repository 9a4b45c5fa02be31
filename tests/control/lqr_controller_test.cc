// Tests of the LQR kinds' controller law (engine/control/lqr_controller.h) and of the law as a
// value (engine/control/linear_controller.h): the realisation's frequency response against the
// product of the filter sections' own responses (measurement.h) and the gain, in both domains;
// the state order per structure; the start state; the refusal of a gain that couples the
// planes; interpolation and the plane comparison.

#include "engine/control/lqr_controller.h"

#include <gtest/gtest.h>

#include <complex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/control/controller_kinds.h"
#include "engine/control/design_failure.h"
#include "engine/control/measurement.h"
#include "tests/control/control_test_support.h"

namespace buckle::control {
namespace {

using cd = std::complex<double>;
using Matrix2cd = Eigen::Matrix2cd;

const SchedulePoint& default_point() {
  static const SchedulePoint pt = design_point(*test_support::paper_plant(), ControllerParameters{}, 1500.0);
  return pt;
}

// C (x I - A)^-1 B + D of the composed law at x = e^{j 2 pi f T} (discrete) or j 2 pi f
// (continuous).
Matrix2cd response(const PlaneLaw& plane, double f, double fs, TimeDomain domain) {
  const StateSpace law = composed(plane);
  const double w = 2 * std::numbers::pi * f;
  const cd x = domain == TimeDomain::discrete ? std::exp(cd(0, w / fs)) : cd(0, w);
  const int n = law.states();
  const Eigen::MatrixXcd M = x * Eigen::MatrixXcd::Identity(n, n) - law.A.cast<cd>();
  return law.C.cast<cd>() * M.partialPivLu().solve(law.B.cast<cd>()) + law.D.cast<cd>();
}

cd section(const FirstOrderSection& s, double f, double fs, TimeDomain domain) {
  return domain == TimeDomain::discrete ? discrete_response(s, f, fs) : continuous_response(s, f);
}

// The chain's response per plane: H_l(f) * -(G_y + H_d(f) G_d + H_i(f) G_i), G's plane blocks
// at inputs and gauges p, p + 2; to 1e-10 of its largest entry (the realisation's solve).
TEST(LqrController, FrequencyResponseIsTheChainOfFilterSectionsAndGain) {
  for (const int variant : {0, 1, 2}) {
    ControllerParameters p;
    if (variant == 1) p.command_lowpass_Hz = 0.0;
    if (variant == 2) p.kind = ControllerKind::lqr;
    SCOPED_TRACE("variant " + std::to_string(variant));
    const SchedulePoint pt = design_point(*test_support::paper_plant(), p, 1500.0);
    const double fs = p.sample_rate_Hz;
    for (const TimeDomain domain : {TimeDomain::discrete, TimeDomain::continuous}) {
      const bool discrete = domain == TimeDomain::discrete;
      const FirstOrderSection hp = discrete ? highpass_differentiator_discrete(p.highpass_cutoff_Hz, fs)
                                            : highpass_differentiator_continuous(p.highpass_cutoff_Hz);
      const FirstOrderSection in = discrete ? integrator_discrete(fs) : integrator_continuous();
      const FirstOrderSection lp = discrete ? lowpass_discrete(p.command_lowpass_Hz, fs)
                                            : lowpass_continuous(p.command_lowpass_Hz);
      const LinearController& law = pt.law(domain);
      for (int plane = 0; plane < 2; ++plane)
        for (const double f : {0.7, 19.0, 200.0, 1300.0, 4100.0}) {
          Matrix2cd expected;
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) {
              const int i = plane + 2 * r, j = plane + 2 * c;
              const cd integral = variant == 2 ? 0.0 : section(in, f, fs, domain) * pt.strain_gain(i, 8 + j);
              expected(r, c) = -(pt.strain_gain(i, j) + section(hp, f, fs, domain) * pt.strain_gain(i, 4 + j) + integral);
              if (p.command_lowpass_Hz > 0) expected(r, c) *= section(lp, f, fs, domain);
            }
          const Matrix2cd got = response(law.planes[plane], f, fs, domain);
          EXPECT_LE((got - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff())
              << (discrete ? "discrete" : "continuous") << ", plane " << plane << ", f = " << f << " Hz";
        }
    }
  }
}

// [w_1 w_2 | s_1 s_2 | l_A l_B]: 6 states for the default, 4 without low-pass or without
// integral action, 2 for LQR without low-pass; the same in both domains; three blocks with the
// low-pass, two without.
TEST(LqrController, StateOrderPerStructure) {
  for (const auto& [kind, lowpass, states] : {std::tuple{ControllerKind::integral_lqr, 300.0, 6},
                                              std::tuple{ControllerKind::integral_lqr, 0.0, 4},
                                              std::tuple{ControllerKind::lqr, 300.0, 4},
                                              std::tuple{ControllerKind::lqr, 0.0, 2}}) {
    ControllerParameters p;
    p.kind = kind;
    p.command_lowpass_Hz = lowpass;
    const LinearController d = lqr_controller(default_point().strain_gain, p, TimeDomain::discrete, 1500.0);
    const LinearController c = lqr_controller(default_point().strain_gain, p, TimeDomain::continuous, 1500.0);
    for (int plane = 0; plane < 2; ++plane) {
      EXPECT_EQ(d.planes[plane].states(), states);
      EXPECT_EQ(c.planes[plane].states(), states);
      EXPECT_EQ(d.planes[plane].blocks.size(), lowpass > 0 ? 3u : 2u);
      const StateSpace law = composed(d.planes[plane]);
      EXPECT_EQ(law.A.rows(), states);
      EXPECT_EQ(law.B.cols(), 2);
      EXPECT_EQ(law.C.rows(), 2);
    }
  }
}

// The start state for a constant strain y0 is a fixed point of the law in the differentiator
// rows (its steady state, to rounding) and zero in the others (integrators and low-pass start
// at rest).
TEST(LqrController, StartStateIsTheDifferentiatorsSteadyState) {
  const StateSpace law = composed(default_point().discrete.planes[0]);
  const Eigen::Vector2d y0(2e-6, -7e-7);
  const Eigen::VectorXd x0 = start_state(default_point().discrete.planes[0], y0);
  const Eigen::VectorXd x1 = law.A * x0 + law.B * y0;
  EXPECT_LE((x1.head(2) - x0.head(2)).cwiseAbs().maxCoeff(), 1e-14 * x0.head(2).cwiseAbs().maxCoeff());
  EXPECT_EQ(x0.tail(4), Eigen::VectorXd::Zero(4));
  EXPECT_GT(x0.head(2).cwiseAbs().minCoeff(), 0.0);
}

TEST(LqrController, AGainThatCouplesThePlanesIsRefused) {
  Gain G = default_point().strain_gain;
  G(0, 5) = 1.0;  // F_y,A from the rate of gauge 1 in z
  EXPECT_THROW(lqr_controller(G, ControllerParameters{}, TimeDomain::discrete, 0.0), DesignFailure);
}

// The symmetric paper design has identical plane laws; a z weight of its own parts them.
TEST(LinearController, PlanesIdenticalOnlyForEqualPlaneWeights) {
  EXPECT_TRUE(planes_identical(default_point().discrete));
  ControllerParameters p;
  p.q.q1_z = 1e11;
  EXPECT_FALSE(planes_identical(design_point(*test_support::paper_plant(), p, 1500.0).discrete));
}

// Block by block: the gauge filters and the low-pass are the same at both loads and stay as
// they are; the gain block is (1 - w) a + w b entry by entry (exact at w = 0 and 1), the load
// alike; laws of another block structure or domain are refused.
TEST(LinearController, InterpolationIsEntryByEntry) {
  const SchedulePoint& a = default_point();
  const SchedulePoint b = design_point(*test_support::paper_plant(), ControllerParameters{}, 2000.0);
  EXPECT_TRUE(same_law(interpolate(a.discrete, b.discrete, 0.0), a.discrete));
  EXPECT_TRUE(same_law(interpolate(a.discrete, b.discrete, 1.0), b.discrete));
  const LinearController m = interpolate(a.discrete, b.discrete, 0.25);
  EXPECT_EQ(m.load_N, 1625.0);
  const LinearBlock &ga = a.discrete.planes[1].blocks[1], &gb = b.discrete.planes[1].blocks[1];
  EXPECT_FALSE(ga.D == gb.D);
  EXPECT_EQ(m.planes[1].blocks[1].D(1, 0), 0.75 * ga.D(1, 0) + 0.25 * gb.D(1, 0));
  for (const int j : {0, 2}) {
    const LinearBlock& f = m.planes[0].blocks[j];
    EXPECT_TRUE(f.A == a.discrete.planes[0].blocks[j].A && f.D == a.discrete.planes[0].blocks[j].D) << j;
  }
  EXPECT_THROW(interpolate(a.discrete, a.continuous, 0.5), std::invalid_argument);
  ControllerParameters no_lowpass;
  no_lowpass.command_lowpass_Hz = 0.0;
  EXPECT_THROW(interpolate(a.discrete, lqr_controller(a.strain_gain, no_lowpass, TimeDomain::discrete, 0.0), 0.5),
               std::invalid_argument);
}

// Collects the [controller] kind choices of ControllerParameters::visit (the study-file names).
struct KindChoices {
  std::vector<std::pair<std::string, ControllerKind>> kinds;
  void number(std::string_view, double&, std::string_view, std::string_view) {}
  void integer(std::string_view, int&, std::string_view, std::string_view) {}
  void flag(std::string_view, bool&, std::string_view) {}
  void number_list(std::string_view, std::vector<double>&, std::string_view, std::string_view) {}
  template <class E>
  void choice(std::string_view key, E&, ChoiceList<E> choices, std::string_view) {
    if constexpr (std::is_same_v<E, ControllerKind>)
      if (key == "kind")
        for (const auto& [name, kind] : choices) kinds.emplace_back(name, kind);
  }
  template <class F>
  void table(std::string_view, F&& f) {
    f(*this);
  }
};

// Every kind is in the registry under its study-file name; only "none" has no controller.
TEST(ControllerKinds, RegistryNamesEveryKind) {
  KindChoices choices;
  ControllerParameters parameters;
  parameters.visit(choices);
  ASSERT_EQ(choices.kinds.size(), 4u);
  for (const auto& [name, kind] : choices.kinds) EXPECT_EQ(kind_name(kind), name);
  EXPECT_EQ(kind_name(ControllerKind::none), "none");
  EXPECT_EQ(kind_name(ControllerKind::lqr), "lqr");
  EXPECT_EQ(kind_name(ControllerKind::integral_lqr), "integral_lqr");
  EXPECT_EQ(kind_name(ControllerKind::integral_lqg), "integral_lqg");
  ControllerParameters p;
  EXPECT_TRUE(has_controller(p));
  p.kind = ControllerKind::lqr;
  EXPECT_TRUE(has_controller(p));
  p.kind = ControllerKind::none;
  EXPECT_FALSE(has_controller(p));
  EXPECT_THROW(design_point(*test_support::paper_plant(), p, 0.0), std::logic_error);
}

}  // namespace
}  // namespace buckle::control
