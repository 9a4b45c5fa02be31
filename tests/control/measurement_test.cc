// Tests of the measurement chain's filters (engine/control/measurement.h): the Tustin
// discretisations against their continuous forms (closed-form frequency responses), the
// prewarping, the trapezoidal integrator, steady states and stability up to Nyquist.

#include "engine/control/measurement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace buckle::control {
namespace {

constexpr double kPi = std::numbers::pi;
using cd = std::complex<double>;

// Runs a section over an input sequence from state x0; returns the outputs.
std::vector<double> run(const FirstOrderSection& s, const std::vector<double>& in, double x0 = 0.0) {
  std::vector<double> out;
  double x = x0;
  for (const double u : in) {
    out.push_back(s.c * x + s.d * u);
    x = s.a * x + s.b * u;
  }
  return out;
}

// Rounding of evaluating a discrete section d + c b / (z - a) (measurement.cc) at z = e^{j w T}:
// near the pole (z ~ a ~ 1: low frequencies with low cutoffs) forming z - a costs ~2 eps
// absolute, so the result carries ~2 eps |c b| / |z - a|^2, plus ~eps |d| from the sum; and the
// section's own coefficients (from tan) are rounded the same way. 16 times that as the bound
// (observed up to ~3x the unmultiplied estimate). The continuous form, d + c b / (j w - a)
// with a <= 0, has |j w - a| >= |a| and needs no such term.
double evaluation_rounding(const FirstOrderSection& s, double f, double fs) {
  const cd z = std::exp(cd(0.0, 2 * kPi * f / fs));
  constexpr double eps = std::numeric_limits<double>::epsilon();
  return 16 * eps * (std::abs(s.d) + std::abs(s.c * s.b) / std::norm(z - s.a));
}

// The bilinear transform s = a (z - 1) / (z + 1) maps z = e^{j w T} to s = j a tan(w T / 2), so
// a Tustin section must satisfy H_d(e^{j w T}) = H_c(j a tan(w T / 2)) at every frequency, with
// a = w_c / tan(w_c T / 2) for the prewarped filters and a = 2 / T for the integrator. Checked
// at frequencies from 0.1 Hz to 0.45 fs: two evaluations of rational functions of degree 1,
// so rounding only: 1e-12 relative plus evaluation_rounding() of the discrete form.
TEST(Measurement, TustinSectionsMatchTheirContinuousFormsOnTheWarpedAxis) {
  for (const double fs : {1e3, 1e4, 5e4}) {
    const double T = 1.0 / fs;
    for (const double fc : {0.5, 50.0, 200.0, 0.4 * fs}) {
      const double wc = 2 * kPi * fc;
      const double a = wc / std::tan(wc * T / 2);
      struct Pair {
        const char* name;
        FirstOrderSection d, c;
        double a;
      };
      for (const Pair& p : {Pair{"differentiator", highpass_differentiator_discrete(fc, fs),
                                 highpass_differentiator_continuous(fc), a},
                            Pair{"low-pass", lowpass_discrete(fc, fs), lowpass_continuous(fc), a},
                            Pair{"integrator", integrator_discrete(fs), integrator_continuous(), 2.0 / T}}) {
        for (const double f : {0.1, 3.0, 0.01 * fs, 0.2 * fs, 0.45 * fs}) {
          SCOPED_TRACE(std::string(p.name) + ": fs = " + std::to_string(fs) + ", fc = " + std::to_string(fc) +
                       ", f = " + std::to_string(f));
          const cd hd = discrete_response(p.d, f, fs);
          const double f_warped = p.a * std::tan(2 * kPi * f * T / 2) / (2 * kPi);
          const cd hc = continuous_response(p.c, f_warped);
          EXPECT_LT(std::abs(hd - hc), 1e-12 * std::abs(hc) + evaluation_rounding(p.d, f, fs));
        }
      }
    }
  }
}

// Prewarping puts the cutoff exactly where the continuous filter has it: at f_c the discrete
// differentiator equals the continuous one, w_c j w_c / (j w_c + w_c), magnitude w_c / sqrt(2)
// and phase 45 degrees (rounding: 1e-12 relative plus evaluation_rounding()).
TEST(Measurement, PrewarpedDifferentiatorIsExactAtTheCutoff) {
  for (const double fs : {1e3, 1e4, 1e5}) {
    for (const double fc : {1.0, 100.0, 200.0, 0.3 * fs, 0.49 * fs}) {
      SCOPED_TRACE("fs = " + std::to_string(fs) + ", fc = " + std::to_string(fc));
      const double wc = 2 * kPi * fc;
      const FirstOrderSection d = highpass_differentiator_discrete(fc, fs);
      const cd hd = discrete_response(d, fc, fs);
      const cd hc = continuous_response(highpass_differentiator_continuous(fc), fc);
      const double tol = 1e-12 * wc + evaluation_rounding(d, fc, fs);
      EXPECT_NEAR(std::abs(hd), wc / std::sqrt(2.0), tol);
      EXPECT_NEAR(std::abs(hc), wc / std::sqrt(2.0), 1e-12 * wc);
      EXPECT_NEAR(std::arg(hd), kPi / 4, tol / wc);
      EXPECT_LT(std::abs(hd - hc), tol);
    }
  }
}

// At low frequency the differentiator is d/dt: H(j w) -> j w. With fs = 10 kHz, f_c = 200 Hz,
// f = 1 Hz, H_d / (j w) = r / (1 + j r w / w_c) with the warping ratio
//   r = [tan(w T/2) / (w T/2)] / [tan(w_c T/2) / (w_c T/2)] = 1 - (w_c T)^2 / 12 + O(x^4, (wT)^2),
// x = w_c T / 2 (tan x / x = 1 + x^2/3 + 2 x^4/15), so
//   |H_d| / w = 1 - (w_c T)^2 / 12 - (f / f_c)^2 / 2 = 1 - 1.316e-3 - 1.25e-5,
//   arg(H_d / (j w)) = -atan(r f / f_c) = -f / f_c (1 - 1.3e-3) = -5e-3.
// The neglected terms are x^4/45 = 3.5e-7, (w T)^2 / 12 = 3.3e-8 and products of the two
// expansions (~2e-8): magnitude to 1e-6, phase to 1e-5 (the 1.3e-3 relative correction of the
// phase is 6.6e-6). The prewarping trades exact cutoff for a slope 0.13 % low at DC; the
// continuous filter's slope tends to 1 (checked too: 1 - 1.25e-5 to 1e-9).
TEST(Measurement, DifferentiatorApproachesJOmegaAtLowFrequency) {
  const double fs = 1e4, fc = 200.0, f = 1.0, T = 1.0 / fs;
  const double w = 2 * kPi * f, wcT = 2 * kPi * fc * T;
  const cd hd = discrete_response(highpass_differentiator_discrete(fc, fs), f, fs);
  const cd ratio = hd / cd(0.0, w);
  const double expected_slope = 1 - wcT * wcT / 12 - 0.5 * (f / fc) * (f / fc);
  EXPECT_NEAR(std::abs(ratio), expected_slope, 1e-6);
  EXPECT_NEAR(std::arg(ratio), -f / fc, 1e-5);
  EXPECT_NEAR(std::abs(ratio), 1.0, 1.4e-3) << "approaches j omega up to the prewarping factor";
  const cd hc = continuous_response(highpass_differentiator_continuous(fc), f);
  EXPECT_NEAR(std::abs(hc / cd(0.0, w)), 1 - 0.5 * (f / fc) * (f / fc), 1e-9);
  // And the slope converges as f -> 0 (the O(f^2) term vanishes, the prewarping factor stays).
  const cd low =
      discrete_response(highpass_differentiator_discrete(fc, fs), 1e-3, fs) / cd(0.0, 2 * kPi * 1e-3);
  EXPECT_NEAR(std::abs(low), 1 - wcT * wcT / 12, 1e-6);
}

// The integrator is the trapezoidal rule, H(z) = (T/2)(z + 1)/(z - 1) from rest (zero state,
// zero input before k = 0): out[k] = T (in[0]/2 + in[1] + ... + in[k-1] + in[k]/2) + T in[0]/2.
// On a ramp from zero, in[k] = s k T, that is exactly s (k T)^2 / 2 (trapezoidal integration is
// exact for linear functions); rounding of k additions: 1e-13 relative for k <= 2000. With an
// offset c the extra T c / 2 of the first half sample appears (the input is taken to step from
// 0 to c at k = 0 and the trapezoid spans [-T, 0] too).
TEST(Measurement, IntegratorIsTheTrapezoidalRule) {
  const double fs = 1e4, T = 1.0 / fs, slope = 3.7, offset = -0.8;
  const FirstOrderSection s = integrator_discrete(fs);
  std::vector<double> ramp, shifted;
  for (int k = 0; k <= 2000; ++k) {
    ramp.push_back(slope * k * T);
    shifted.push_back(offset + slope * k * T);
  }
  const std::vector<double> out = run(s, ramp), out2 = run(s, shifted);
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * T;
    EXPECT_NEAR(out[k], slope * t * t / 2, 1e-13 * std::max(1e-12, slope * t * t / 2)) << k;
    const double expected = slope * t * t / 2 + offset * (t + T / 2);
    EXPECT_NEAR(out2[k], expected, 1e-13 * std::abs(offset) + 1e-13 * std::abs(expected)) << k;
  }
}

// Low-pass: DC gain 1 (exactly up to rounding, evaluation_rounding(): g (1 + (1 + p)/(1 - p)) = 1
// algebraically) and -3.01 dB (1/sqrt 2) at f_u thanks to the prewarping, for the discrete and
// continuous forms.
TEST(Measurement, LowpassHasUnitDcGainAndMinus3dBAtTheCutoff) {
  for (const double fs : {1e3, 1e4}) {
    for (const double fu : {10.0, 300.0, 0.45 * fs}) {
      SCOPED_TRACE("fs = " + std::to_string(fs) + ", fu = " + std::to_string(fu));
      const FirstOrderSection d = lowpass_discrete(fu, fs), c = lowpass_continuous(fu);
      const double dc_tol = evaluation_rounding(d, 0.0, fs);
      EXPECT_NEAR(std::abs(discrete_response(d, 0.0, fs)), 1.0, dc_tol);
      EXPECT_NEAR(std::abs(continuous_response(c, 0.0)), 1.0, 1e-14);
      EXPECT_NEAR(std::abs(discrete_response(d, fu, fs)), 1 / std::sqrt(2.0),
                  1e-12 + evaluation_rounding(d, fu, fs));
      EXPECT_NEAR(std::abs(continuous_response(c, fu)), 1 / std::sqrt(2.0), 1e-12);
      EXPECT_NEAR(20 * std::log10(std::abs(discrete_response(d, fu, fs))), -3.0103, 1e-4);
      // Steady state of a constant input is the input itself.
      const double in = 2.5;
      EXPECT_NEAR(d.c * d.steady_state(in) + d.d * in, in, dc_tol * in);
    }
  }
}

// steady_state(): the differentiator fed the constant it has always seen outputs zero (the
// reset of SampledController relies on it) and stays there; rounding relative to d in.
TEST(Measurement, DifferentiatorSteadyStateGivesZeroOutput) {
  const FirstOrderSection s = highpass_differentiator_discrete(200.0, 1e4);
  for (const double in : {1e-4, -3.0, 250.0}) {
    double x = s.steady_state(in);
    for (int k = 0; k < 100; ++k) {
      EXPECT_NEAR(s.c * x + s.d * in, 0.0, 1e-13 * std::abs(s.d * in)) << k;
      x = s.a * x + s.b * in;
    }
  }
  // A step from that steady state gives the expected kick d * step (direct feedthrough).
  const double x0 = s.steady_state(1.0);
  EXPECT_NEAR(s.c * x0 + s.d * 2.0, s.d * 1.0, 1e-12 * s.d);
}

// A stable analogue section stays stable under Tustin for any cutoff below Nyquist:
// |a| < 1 for the differentiator and the low-pass at cutoffs from 1 Hz to (1 - 1e-6) fs/2
// (where a = -1 + 3e-6), and the continuous poles are in the left half plane. The integrator
// has its pole at z = 1 (marginal, as 1/s).
TEST(Measurement, StableSectionsStayStableUpToNyquist) {
  for (const double fs : {1e3, 1e4, 1e5}) {
    std::vector<double> cutoffs;
    for (double f = 1.0; f < fs / 2; f *= 1.7) cutoffs.push_back(f);
    cutoffs.push_back(0.999 * fs / 2);
    cutoffs.push_back((1 - 1e-6) * fs / 2);
    for (const double fc : cutoffs) {
      SCOPED_TRACE("fs = " + std::to_string(fs) + ", fc = " + std::to_string(fc));
      const FirstOrderSection d = highpass_differentiator_discrete(fc, fs), l = lowpass_discrete(fc, fs);
      EXPECT_LT(std::abs(d.a), 1.0);
      EXPECT_LT(std::abs(l.a), 1.0);
      EXPECT_EQ(d.a, l.a) << "same pole";
      EXPECT_LT(highpass_differentiator_continuous(fc).a, 0.0);
      EXPECT_LT(lowpass_continuous(fc).a, 0.0);
    }
  }
  EXPECT_EQ(integrator_discrete(1e4).a, 1.0);
  EXPECT_EQ(integrator_continuous().a, 0.0);
}

}  // namespace
}  // namespace buckle::control
