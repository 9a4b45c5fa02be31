#pragma once
// Closed-loop stability at a frozen axial load (the fast path to F_max; paper Fig. 4 reasons).
//
// At a frozen load F the truth plant of each plane, the sampled controller with the gain in
// force at F (gain_schedule.h), the Tustin filters (measurement.h) and the optional command
// low-pass form a linear time-invariant discrete system per plane (the planes are uncoupled;
// saturation, being nonlinear, is ignored here):
//   x+ = E x + G_u u,  u = c_l l + d_l u_c,  l+ = a_l l + b_l u_c           (plant, low-pass)
//   u_c = -(G_y y + G_d (c_d w + d_d y) + G_i (c_i s + d_i y)),  y = C x    (controller)
//   w+ = a_d w + b_d y,  s+ = a_i s + b_i y                                 (filters)
// It is stable iff the spectral radius of its matrix is < 1. In continuous time (analysis
// form, continuous filters) the same loop is stable iff the spectral abscissa is < 0. Both
// planes are analysed unless their loops are the same matrix (truth planes bit-identical and
// equal plane gains at that load: weights that differ between the planes give z its own
// boundary even on a symmetric structure); a search decides an unstable load by the first plane
// found unstable.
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
// (dense_eigenvalues.h) and reduced to Hessenberg form (hessenberg.h), and every trial of the
// narrowing is first tried by one eigenvalue on that form (unstable_eigenvalue_near: an
// eigenvalue outside proves the loop unstable, as the whole spectrum would, at the cost of a
// few O(n^2) solves); trials it does not prove unstable are decided by the whole spectrum of
// the same form. Same decisions and tolerance: two of the default design's three narrowing
// trials are proven unstable by one eigenvalue, four of the passive beam's eleven; the default
// design's search went from 59.1 to 52.3 ms (dense LU, false-position trials only) and then to
// 46.5 ms (bench/PERFORMANCE_HISTORY.md).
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
#include "engine/simulate/truth_plant.h"

namespace buckle::simulate {

enum class TimeDomain { discrete, continuous };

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

// The closed-loop matrix of plane p (0 = y, 1 = z) at load F (the system above, states ordered
// plant x, differentiator w, integrator s, low-pass l); `plant_states` receives n.
Eigen::MatrixXd closed_loop_matrix(const TruthPlant& truth, control::GainSchedule* schedule,
                                   const control::ControllerParameters& controller, double F_N, int plane,
                                   TimeDomain domain, int& plant_states);

// Stability of the closed loop at load F.
LoopStability loop_stability(const TruthPlant& truth, control::GainSchedule* schedule,
                             const control::ControllerParameters& controller, double F_N,
                             TimeDomain domain = TimeDomain::discrete);

// A proof of instability at load F from one eigenvalue: the eigenvalue of plane p's loop
// nearest to `predicted`, by inverse iteration on the Hessenberg form of the balanced loop
// matrix (inverse_iteration.h, eigenpair_near: converged to a residual <= 1e-12 ||L||_1, so it
// is an exact eigenvalue of a matrix that near L), returned only if it lies decisively outside
// the stability region (|z| - 1, or Re s, > 1e-9 ||L||_1). Costs a dgebal (0.28 ms), the
// reduction (0.57 ms) and a few solves of 0.01-0.03 ms, against 3.4-3.8 ms more for the QR
// algorithm on the same form (the search reuses its balancing and, where the proof fails, its
// form); nullopt proves nothing (the eigenvalue found lies inside, or did not converge).
std::optional<std::complex<double>> unstable_eigenvalue_near(const TruthPlant& truth, control::GainSchedule* schedule,
                                                             const control::ControllerParameters& controller,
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
  // Narrowing: every trial is first tried with unstable_eigenvalue_near (a few O(n^2) solves
  // on the Hessenberg form instead of the QR algorithm); false: every trial is decided by the
  // whole spectrum.
  bool single_eigenvalue_shortcut = true;
};

StabilityBoundary stability_boundary(const TruthPlant& truth, control::GainSchedule* schedule,
                                     const control::ControllerParameters& controller,
                                     const BoundaryOptions& options);

}  // namespace buckle::simulate
