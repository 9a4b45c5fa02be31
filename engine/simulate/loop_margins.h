#pragma once
// Margins of the sampled frozen-load loop of one plane (stability.h's loop), how far a design
// runs from the edge, and the load limits that follow from required margins.
//
// The loop at load F, plane p (states as in stability.h):
//   plant   x+ = E x + G u,  y = C x          E [n x n], G [n x 2], C [2 x n] (frozen_plant, discrete:
//                                            includes the computation delay and the anti-aliasing filter)
//   law     x_c+ = A_c x_c + B_c y,  u = C_c x_c + D_c y   (control::composed of the law in force)
// The sign convention is u = K y (the law's output is the command, no minus sign), so
//   P(z) = C (zI - E)^-1 G,   K(z) = D_c + C_c (zI - A_c)^-1 B_c        [2 x 2] each
//   S_i(z) = (I - K(z) P(z))^-1       the sensitivity at the plant input (= (I + K' P)^-1 for the
//                                    negative-feedback controller K' = -K)
//
// Sensitivity peak: max over the unit circle z = e^{j theta}, theta in (0, pi], of
// sigma_max(S_i). The grid: 400 points logarithmic in theta from 2 pi 0.1 Hz T to pi, plus for
// every loop eigenvalue lambda with Im >= 0 and |lambda| > 0.3 its angle and that angle
// +-{0.5, 1, 2} (1 - |lambda|) (a resonance's half width), then golden-section refinement
// (to 1e-6 rad) of every local maximum of the grid within half of the largest. P is evaluated
// on E's Hessenberg form (E = Q H Q^T, numerics/hessenberg.h): O(n^2) per frequency.
//
// Gain margin: the interval [g_lo, g_hi] around 1 of input gains g (u -> g u, i.e. G -> g G)
// for which the loop stays stable (spectral radius < 1): from g = 1 outwards in steps of 5 %
// (down to 0.01, up to 10) to the first unstable gain, then bisection to 1e-3 relative. It is
// the connected interval containing 1 as seen at that resolution; g_lo = 0 when the loop is
// stable down to g = 0.01 (below F_cr; at g = 0 itself the law's integrators sit on the unit
// circle), g_hi = inf when stable up to 10.
//
// Extra delay tolerated: the smallest additional computation delay Delta [samples] (on top of
// the plant's own, controller.computation_delay_samples) that makes the loop unstable, found by
// adding it to the sampled plant exactly (numerics/input_delay.h, the modified z-transform; not
// from phase margins): Delta scanned in steps of 0.1 samples up to 4, then bisection to 0.005
// samples; inf if stable to 4 samples, 0 if the loop is unstable without extra delay.
//
// Higher modes: among the complex loop eigenvalues whose eigenvector is dominated (modal energy
// in the unloaded modes, as stability.h's critical mode) by a structural mode >= 3, the one
// with the largest |z|: the uncontrolled mode closest to the unit circle, with its distance
// 1 - |z|. (Real eigenvalues are left out: near 1 they are the law's integrators, whose
// eigenvectors' small plant parts say nothing of a mode.)
//
// Units: F in N, T in s, frequencies in Hz, delays in samples.

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "engine/control/controller_parameters.h"
#include "engine/control/gain_schedule.h"
#include "engine/control/linear_controller.h"
#include "engine/simulate/plant_zeros.h"
#include "engine/simulate/stability.h"
#include "engine/simulate/truth_plant.h"

namespace buckle::simulate {

// The loop's parts at one load and plane (the discrete domain).
struct LoopParts {
  Eigen::MatrixXd E, G, C;
  control::StateSpace law;
};
LoopParts loop_parts(const TruthPlant& truth, control::GainSchedule& schedule, double F_N, int plane);

// The loop matrix with the input scaled by g: [E + g G D_c C, g G C_c; B_c C, A_c].
Eigen::MatrixXd scaled_loop_matrix(const LoopParts& parts, double gain);
double spectral_radius(const Eigen::MatrixXd& L);

// S_i(e^{j theta}) = (I - K P)^-1 at one angle theta = omega T [rad], evaluated directly (dense
// complex solves; the reference the peak's evaluation is checked against).
Eigen::Matrix2cd input_sensitivity_direct(const LoopParts& parts, double theta);

struct SensitivityPeak {
  double peak = 0;          // max sigma_max(S_i) on the unit circle
  double frequency_Hz = 0;  // where
  int evaluations = 0;      // frequencies evaluated
};
// `stop_above`: the search may end as soon as a value above it is found (the peak is then that
// value, a lower bound of the true peak).
SensitivityPeak input_sensitivity_peak(const LoopParts& parts, double T_s, double stop_above = INFINITY);

struct GainInterval {
  double lo = NAN, hi = NAN;  // NaN: unstable at g = 1
};
GainInterval gain_margin_interval(const LoopParts& parts);

// The extra delay tolerated (above). `plant`: the plane's truth plant (its delay is the base).
double extra_delay_tolerated(const PlanarPlant& plant, const control::StateSpace& law, double F_N, double T_s);

struct HigherModeProximity {
  int mode = 0;               // 1-based structural mode (0: none found)
  double modulus = NAN;       // |z| of its loop eigenvalue
  double frequency_Hz = NAN;
  double distance = NAN;      // 1 - |z|
};
HigherModeProximity closest_higher_mode(const TruthPlant& truth, const LoopParts& parts, int plane, double T_s);

// Everything above for one plane at one load, with the plane's RHP poles and zeros and the
// sensitivity floor (plant_zeros.h; tau = (delay + 1/2) T).
struct PlaneMargins {
  int plane = 0;
  std::vector<ChannelPolesZeros> channels;  // symmetric, antisymmetric
  double sensitivity_floor = 1.0;            // max over the channels
  double spectral_radius = NAN;
  SensitivityPeak peak;
  GainInterval gain;
  double extra_delay_samples = NAN;
  HigherModeProximity higher;
};
struct LoadMargins {
  double load_N = 0;
  std::vector<PlaneMargins> planes;  // y, z
};
LoadMargins load_margins(const TruthPlant& truth, control::GainSchedule& schedule, double F_N);

// ---- required margins and the loads they allow ----
struct MarginRequirements {
  double sensitivity_peak = INFINITY;  // max allowed ||S_i||_inf
  double gain_lo = 1.0, gain_hi = 1.0;  // the loop must be stable for every input gain in [lo, hi] (0 < lo <= 1 <= hi)
};

// Whether every truth plant of `truths` (the nominal one and its zeta_higher variants) with
// the law in force at F is stable for every gain of [gain_lo, gain_hi] (tested at 1, at both
// ends and at steps of at most 5 % between) and has ||S_i||_inf <= sensitivity_peak, in
// every plane. `failed` receives what failed first ("stable", "gain", "sensitivity_peak").
bool meets_margins(const std::vector<const TruthPlant*>& truths, control::GainSchedule& schedule, double F_N,
                   const MarginRequirements& required, std::string* failed = nullptr);

struct RobustBoundary {
  BoundaryStatus status = BoundaryStatus::found;
  double F_max_robust_N = NAN;  // the largest load up to which every load meets the margins
  std::string failed;           // what failed first just above it ("" when met to the end)
  int evaluations = 0;
};
// The scan-and-narrow search of stability_boundary (the same scan loads: steps, design loads,
// loads before gain jumps; bisection to options.tolerance_N) on meets_margins. truths[0] is the
// nominal truth.
RobustBoundary robust_boundary(const std::vector<const TruthPlant*>& truths, control::GainSchedule& schedule,
                               const control::ControllerParameters& controller, const MarginRequirements& required,
                               const BoundaryOptions& options);

// The floor of the truth plant at F: the largest over planes and channels (plant_zeros.h).
double plant_sensitivity_floor(const TruthPlant& truth, double F_N, double tau_s);

struct RobustCeiling {
  BoundaryStatus status = BoundaryStatus::found;  // stable_to_end: the floor stays below the
                                                  // peak up to F_hi; unstable_at_start: above at F_lo
  double F_N = NAN;  // the lowest load at which the floor reaches `peak` (to tolerance)
  int evaluations = 0;
};
// Scan from F_lo to F_hi in steps of step_N, then bisection to tolerance_N.
RobustCeiling robust_ceiling(const TruthPlant& truth, double tau_s, double peak, double F_lo_N, double F_hi_N,
                             double step_N, double tolerance_N);

}  // namespace buckle::simulate
