#pragma once
// Closed-loop stability at a frozen axial load (the fast path to F_max; paper Fig. 4 reasons).
//
// At a frozen load F the truth plant of each plane and the controller's law in force at F
// (gain_schedule.h, linear_controller.h: the same law the ramp's sampled controller steps) form
// a linear time-invariant system per plane (the planes are uncoupled):
//   x+ = E x + G_u u,  y = C x                     (plant over one sample, gauge strains)
//   x_c+ = A_c x_c + B_c y,  u = C_c x_c + D_c y   (controller)
//   L = [E + G_u D_c C,  G_u C_c;  B_c C,  A_c]     states ordered plant x, controller x_c
// The controller's nonlinear output stage (stack saturation, output_stage.h) is ignored here:
// the analysis holds where the stacks are not saturated. The loop is stable iff the spectral
// radius of L is < 1. In continuous time (the analysis form of the plant and of the law) the
// same loop is stable iff the spectral abscissa is < 0. Both planes are analysed unless their
// loops are the same matrix (truth planes bit-identical and the controller's plane laws equal at
// that load: weights that differ between the planes give z its own boundary even on a symmetric
// structure); a search decides an unstable load by the first plane found unstable.
//
// F_max_eigen is the lowest load at which the loop is unstable: a scan in load steps from the
// ramp start (scan_step_N, default 500 N, with every design load added, and for the rules with
// a piecewise-constant gain the last load before every gain jump, loads_before_gain_jumps in
// gain_schedule.h) brackets the first loss of stability, and safeguarded false position on the
// eigenvalue that crosses (bisection where that does not pay) narrows it to the tolerance
// (default 0.5 N; stability.cc says how). A window of instability inside one scan step, with
// stable loads above it in that step, can be missed (the search then reports a later crossing
// in the same step: README, f_c = 50 Hz); the ramp simulation has no such blind spot.
// Every loop of one search is balanced with the scaling of the loop at the start load
// (numerics/dense_eigenvalues.h) and reduced to Hessenberg form (numerics/hessenberg.h), and every trial of the
// narrowing is first tested by one eigenvalue on that form (unstable_eigenvalue_near: an
// eigenvalue outside proves the loop unstable, as the whole spectrum would, at the cost of a
// few O(n^2) solves); trials it does not prove unstable are decided by the whole spectrum of
// the same form. Same decisions and tolerance: two of the default design's three narrowing
// trials are proven unstable by one eigenvalue, four of the passive beam's eleven (the time
// this saves: README, Performance).
//
// At the boundary the critical eigenvalue is reported with its frequency and growth rate and
// the structural mode that dominates its eigenvector (by modal mass participation in the
// modes of the truth plane at that load): mode 1 or 2 = a controlled mode, higher = spillover
// into a mode the controller does not know; "controller" when the eigenvector lives mostly in
// the controller's own states.

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <optional>
#include <string>

#include "engine/control/controller_parameters.h"
#include "engine/control/gain_schedule.h"
#include "engine/control/linear_controller.h"
#include "engine/simulate/truth_plant.h"

namespace buckle::simulate {

using control::TimeDomain;

struct CriticalMode {
  double load_N = 0;
  int plane = 0;                  // 0 = y, 1 = z
  std::complex<double> eigenvalue;  // z (discrete) or s (continuous)
  double frequency_Hz = 0;
  double growth_rate_per_s = 0;   // ln|z| / T or Re s
  int structural_mode = 0;        // 1-based mode of the truth plane dominating the eigenvector
  double structural_fraction = 0; // share of the eigenvector energy in that mode
  bool controller_dominated = false;
  std::string kind() const;       // "controlled mode 1", "higher mode 5", "controller"
};

struct LoopStability {
  double radius_or_abscissa = 0;  // spectral radius (discrete) or abscissa (continuous)
  bool stable = false;
  int critical_plane = 0;
};

// Plane p's plant at load F in the analysis's domain: over one controller sample (A = E,
// B = G_u, the exact ZOH maps, from the truth's family where F lies in its interval) or
// continuous (A = the system matrix, B its support-force columns). [n x n], [n x 2].
struct FrozenPlant {
  Eigen::MatrixXd A, B;
};
FrozenPlant frozen_plant(const TruthPlant& truth, int plane, double F_N, TimeDomain domain);

// The closed-loop matrix L of plane p (0 = y, 1 = z) at load F (the system above, states
// ordered plant x, then the controller's); `plant_states` receives n. `schedule` null: the
// passive plant.
Eigen::MatrixXd closed_loop_matrix(const TruthPlant& truth, control::GainSchedule* schedule, double F_N, int plane,
                                   TimeDomain domain, int& plant_states);

// Stability of the closed loop at load F.
LoopStability loop_stability(const TruthPlant& truth, control::GainSchedule* schedule, double F_N,
                             TimeDomain domain = TimeDomain::discrete);

// A proof of instability at load F from one eigenvalue: the eigenvalue of plane p's loop
// nearest to `predicted`, by inverse iteration on the Hessenberg form of the balanced loop
// matrix (numerics/inverse_iteration.h, eigenpair_near: converged to a residual <= 1e-12 ||L||_1, so it
// is an exact eigenvalue of a matrix that near L), returned only if it lies decisively outside
// the stability region (|z| - 1, or Re s, > 1e-9 ||L||_1). It costs a balancing, the
// reduction and a few O(n^2) solves, against the QR algorithm on the same form (the search
// reuses its balancing and, where the proof fails, its form); nullopt proves nothing (the
// eigenvalue found lies inside, or did not converge).
std::optional<std::complex<double>> unstable_eigenvalue_near(const TruthPlant& truth, control::GainSchedule* schedule,
                                                             double F_N, int plane, std::complex<double> predicted,
                                                             TimeDomain domain = TimeDomain::discrete);

CriticalMode critical_mode(const TruthPlant& truth, control::GainSchedule* schedule,
                           const control::ControllerParameters& controller, double F_N,
                           TimeDomain domain = TimeDomain::discrete);

enum class BoundaryStatus { found, stable_to_end, unstable_at_start };
const char* to_string(BoundaryStatus s);

struct StabilityBoundary {
  BoundaryStatus status = BoundaryStatus::found;
  double F_max_eigen_N = 0;      // last stable load (within tolerance)
  double F_crossing_N = NAN;     // |z| - 1 (s: Re s) of the crossing eigenvalue interpolated
                                 // linearly in the final bracket: continuous in the design
                                 // parameters (the optimizer's objective)
  CriticalMode mode;             // just above the boundary
  int evaluations = 0;            // loads whose spectrum (or one-eigenvalue proof) the search
                                  // used (scan + narrowing; not those a parallel scan computed
                                  // above the bracket in vain)
  int narrowing_evaluations = 0;  // of which narrowing the scan's bracket to the tolerance
  int narrowing_by_one_eigenvalue = 0;  // of those, proven unstable by the shortcut alone
  double wall_time_s = 0;
};

struct BoundaryOptions {
  double F_start_N = 0;
  double F_end_N = 0;
  double scan_step_N = 500.0;
  double tolerance_N = 0.5;
  TimeDomain domain = TimeDomain::discrete;
  // Scan loads whose spectra are computed at once, in parallel (OpenMP; the gains are looked
  // up first, in load order, since the schedule's gain cache is not thread-safe). The result
  // does not depend on it: the scan still takes the spectra in load order and stops at the
  // first unstable one; up to threads - 1 spectra above it are computed in vain. 1 inside
  // sweeps, which are parallel over samples already.
  int threads = 1;
  // Narrowing: every trial is first tested with unstable_eigenvalue_near (a few O(n^2) solves
  // on the Hessenberg form instead of the QR algorithm); false: every trial is decided by the
  // whole spectrum.
  bool single_eigenvalue_shortcut = true;
};

StabilityBoundary stability_boundary(const TruthPlant& truth, control::GainSchedule* schedule,
                                     const control::ControllerParameters& controller,
                                     const BoundaryOptions& options);

}  // namespace buckle::simulate
