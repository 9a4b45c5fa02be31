#include "engine/simulate/stability.h"

#include <algorithm>
#include <exception>
#include <array>
#include <stdexcept>
#include <string>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "engine/numerics/dense_eigenvalues.h"
#include "engine/numerics/inverse_iteration.h"
#include "engine/model/modal_analysis.h"

namespace buckle::simulate {
namespace {

// The narrowing's shortcut (stability.h): residual of the inverse iteration relative to
// ||L||_1 of the balanced loop, and the excess that counts as decisively unstable (relative
// to the same norm; |z| - 1 of the default design's loop 0.1-0.2 N above its boundary: ~5e-6).
constexpr double kEigenpairResidual = 1e-12;
constexpr double kDecisiveExcess = 1e-9;
// The narrowing's exception to its bisection safeguard (stability_boundary): an unstable
// false-position trial with g at most this fraction of |h| at the end kept counts as near the root.
constexpr double kNearRoot = 1e-2;

double measure(const Eigen::VectorXcd& ev, TimeDomain domain, int* index = nullptr) {
  Eigen::Index k = 0;
  double v = domain == TimeDomain::discrete ? ev.cwiseAbs().maxCoeff(&k) : ev.real().maxCoeff(&k);
  if (index) *index = static_cast<int>(k);
  return v;
}

}  // namespace

FrozenPlant frozen_plant(const TruthPlant& truth, int p, double F, TimeDomain domain) {
  const PlanarPlant& plant = truth.planes[p];
  FrozenPlant f;
  if (domain == TimeDomain::discrete) {
    const int n = plant.discrete_states();
    Eigen::MatrixXd EG(n, n + 3);
    if (truth.families[p] && F >= truth.families[p]->lo() && F <= truth.families[p]->hi()) {
      truth.families[p]->evaluate(F, EG);
    } else {
      const DiscretePlant d = discretize_exact(plant, F, truth.step_s);
      EG << d.E, d.G;
    }
    f.A = EG.leftCols(n);
    f.B = EG.middleCols(n, 2);
  } else {
    if (plant.delay_samples > 0)
      throw std::invalid_argument(
          "the continuous-time analysis has no computation delay (controller.computation_delay_samples > 0): "
          "use the discrete analysis");
    f.A = plant.system_matrix(F);
    f.B = plant.B.leftCols(2);
  }
  return f;
}

Eigen::MatrixXd closed_loop_matrix(const TruthPlant& truth, control::GainSchedule* schedule, double F, int p,
                                   TimeDomain domain, int& plant_states) {
  const PlanarPlant& plant = truth.planes[p];
  const FrozenPlant f = frozen_plant(truth, p, F, domain);
  const int n = static_cast<int>(f.A.rows());
  plant_states = n;
  if (!schedule) return f.A;  // no controller: the passive structure

  // The controller's law of this plane as one system (linear_controller.h, composed):
  // x_c+ = A_c x_c + B_c y, u = C_c x_c + D_c y, with y = C x the plane's two gauge strains.
  const control::StateSpace law = control::composed(schedule->controller(F, domain).planes[p]);
  // Strains at the two gauges [2 x n] (the sampled plant's outputs in the discrete domain).
  const Eigen::MatrixXd C = (domain == TimeDomain::discrete ? plant.discrete_outputs() : plant.C_out).topRows(2);
  const int m = law.states();
  Eigen::MatrixXd L(n + m, n + m);
  L.topLeftCorner(n, n) = f.A;
  L.topLeftCorner(n, n).noalias() += f.B * (law.D * C);
  L.topRightCorner(n, m).noalias() = f.B * law.C;
  L.bottomLeftCorner(m, n).noalias() = law.B * C;
  L.bottomRightCorner(m, m) = law.A;
  return L;
}

std::string CriticalMode::kind() const {
  if (controller_dominated) return "controller";
  return (structural_mode <= 2 ? "controlled mode " : "higher mode ") + std::to_string(structural_mode);
}

const char* to_string(BoundaryStatus s) {
  switch (s) {
    case BoundaryStatus::found: return "found";
    case BoundaryStatus::stable_to_end: return "stable_to_end";
    case BoundaryStatus::unstable_at_start: return "unstable_at_start";
  }
  return "?";
}

namespace {

// Per plane, the diagonal scaling that balances the loop matrices of one search
// (numerics/dense_eigenvalues.h: that of the first load serves all); empty: each matrix its own.
using Balancing = std::array<Eigen::VectorXd, 2>;

// Plane p's loop at F, balanced by the search's scaling and reduced to Hessenberg form: what a
// one-eigenvalue proof and the whole spectrum share (numerics/hessenberg.h), so that a proof that fails
// costs only its O(n^2) solves.
struct ReducedLoop {
  int plane = 0;
  Eigen::MatrixXd L;      // the loop matrix (dgeev's fallback, the mode report's residual)
  Eigen::VectorXd scale;  // its balancing D
  HessenbergForm form;    // of D^-1 L D
};

ReducedLoop reduced_loop(const TruthPlant& truth, control::GainSchedule* schedule, double F, int p,
                         TimeDomain domain, const Eigen::VectorXd& scale) {
  ReducedLoop r;
  r.plane = p;
  int n = 0;
  r.L = closed_loop_matrix(truth, schedule, F, p, domain, n);
  r.scale = scale.size() == r.L.rows() ? scale : balancing_scale(r.L);
  r.form = hessenberg_form(balanced(r.L, r.scale));
  return r;
}

// Every eigenvalue of the loop at F, per plane (one plane where both loops are the same matrix:
// planes_of; a plane a decided trial did not need is left empty).
struct Spectrum {
  std::vector<Eigen::VectorXcd> planes;
  LoopStability stability;
  std::complex<double> critical;  // the eigenvalue that gives radius_or_abscissa
  Eigen::VectorXcd critical_vector;  // its eigenvector, where already known (the shortcut)
  std::optional<ReducedLoop> critical_loop;  // its plane's reduced loop (spectrum_at with a balancing, a proof)
};

// The planes whose loops at F must be analysed: one when both loops are the same matrix (the
// truth planes bit-identical and the controller's plane gains at F equal), else both. Equal
// truth planes alone are not enough: weights that differ between the planes (q1_z against q1_y,
// or a design model with different planes) give the z loop its own boundary (a test:
// symmetric truth, z weights 1e-3 of y, z unstable from ~3600 N while y holds to 3710 N).
int planes_of(const TruthPlant& truth, control::GainSchedule* schedule, double F, TimeDomain domain) {
  if (!truth.model->planes_identical) return 2;
  if (!schedule) return 1;
  return control::planes_identical(schedule->controller(F, domain)) ? 1 : 2;
}

bool is_stable(double radius_or_abscissa, TimeDomain domain) {
  return domain == TimeDomain::discrete ? radius_or_abscissa < 1.0 : radius_or_abscissa < 0.0;
}

// With `balancing` (a search) every plane's loop is reduced with its scaling and the critical
// plane's reduction kept; `reduced` is one plane's reduction already computed (a failed proof).
// The planes are taken from `first_plane` on; with `decide` (a narrowing trial) the first
// unstable plane ends it: it decides the trial, and the other plane's spectrum would not
// change the decision. Only a stable loop needs every plane.
Spectrum spectrum_at(const TruthPlant& truth, control::GainSchedule* schedule, double F, TimeDomain domain, const Balancing* balancing = nullptr,
                     std::optional<ReducedLoop> reduced = std::nullopt, int first_plane = 0, bool decide = false) {
  Spectrum s;
  s.stability.radius_or_abscissa = -INFINITY;
  const int planes = planes_of(truth, schedule, F, domain);
  s.planes.assign(planes, Eigen::VectorXcd());
  for (int i = 0; i < planes; ++i) {
    const int p = (first_plane + i) % planes;
    std::optional<ReducedLoop> loop;
    if (reduced && reduced->plane == p) {
      loop = std::move(reduced);
      reduced.reset();
    } else if (balancing) {
      loop = reduced_loop(truth, schedule, F, p, domain, (*balancing)[p]);
    }
    if (loop) {
      s.planes[p] = eigenvalues_of(loop->form, loop->L);
    } else {
      int n = 0;
      s.planes[p] = dense_eigenvalues(closed_loop_matrix(truth, schedule, F, p, domain, n));
    }
    int k = 0;
    const double v = measure(s.planes[p], domain, &k);
    if (v > s.stability.radius_or_abscissa) {
      s.stability.radius_or_abscissa = v;
      s.stability.critical_plane = p;
      s.critical = s.planes[p](k);
      s.critical_loop = std::move(loop);
    }
    if (decide && !is_stable(v, domain)) break;
  }
  s.stability.stable = is_stable(s.stability.radius_or_abscissa, domain);
  return s;
}

// g(F): spectral radius - 1 (discrete) or spectral abscissa (continuous); < 0 <=> stable.
double g_of(const Spectrum& s, TimeDomain domain) {
  return domain == TimeDomain::discrete ? s.stability.radius_or_abscissa - 1.0 : s.stability.radius_or_abscissa;
}

// The measure g of one eigenvalue: |z| - 1 (discrete) or Re s (continuous); > 0: unstable.
double excess(std::complex<double> z, TimeDomain domain) {
  return domain == TimeDomain::discrete ? std::abs(z) - 1.0 : z.real();
}

// One eigenvalue followed from load to load: the one nearest to `reference` in `plane`, and for
// a complex reference the nearest of those on the same side of the real axis. An oscillating
// mode stays complex across a bracket, while the loops have real eigenvalues just inside z = 1
// (the integral states) that never cross. Why not simply the nearest in the plane: in a Monte
// Carlo sample that is one of those real eigenvalues (|z - ref| 0.0121 against 0.0128 for the
// crossing pair), and false position on its flat excess needs 7 trials instead of 4. Its
// excess h <= g, and h = g where the followed eigenvalue is the critical one.
std::complex<double> followed(const Spectrum& s, int plane, std::complex<double> reference) {
  if (s.planes.empty()) return reference;
  const Eigen::VectorXcd& ev = s.planes[std::min<size_t>(plane, s.planes.size() - 1)];
  if (ev.size() == 0) return reference;  // a plane a decided trial did not need
  Eigen::Index best = -1;
  double nearest = INFINITY;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    const bool same_side = reference.imag() == 0.0 || ev(k).imag() * reference.imag() > 0.0;
    const double d = std::abs(ev(k) - reference);
    if (same_side && d < nearest) {
      nearest = d;
      best = k;
    }
  }
  if (best < 0) (ev.array() - reference).abs().minCoeff(&best);  // no eigenvalue on that side
  return ev(best);
}

// The crossing eigenvalue predicted at a trial a fraction u of the way from lo to hi: its
// excess (|z| - 1, or Re s) from false position's line, its angle (discrete) or imaginary part
// (continuous) interpolated linearly between za at lo and zb at hi.
std::complex<double> predicted_eigenvalue(std::complex<double> za, std::complex<double> zb, double u,
                                          double predicted_excess, TimeDomain domain) {
  if (domain == TimeDomain::continuous) return {predicted_excess, za.imag() + u * (zb.imag() - za.imag())};
  const double turn = std::remainder(std::arg(zb) - std::arg(za), 2 * std::numbers::pi);
  return std::polar(1.0 + predicted_excess, std::arg(za) + u * turn);
}

// A vector x of the loop's Hessenberg form as a unit eigenvector of L = D Q H Q^T D^-1: D Q x.
Eigen::VectorXcd loop_vector(const ReducedLoop& loop, const Eigen::VectorXcd& x) {
  Eigen::VectorXcd v = loop.scale.cast<std::complex<double>>().cwiseProduct(times_Q(loop.form, x));
  v.normalize();
  return v;
}

// An eigenvalue of the reduced loop decisively outside the stability region, by inverse
// iteration from `predicted` (stability.h, unstable_eigenvalue_near); its vector is L's.
std::optional<NearestEigenpair> proven_unstable(const ReducedLoop& loop, std::complex<double> predicted,
                                                TimeDomain domain) {
  const double norm = loop.form.norm_1;  // ||B||_1 of the balanced loop B = D^-1 L D
  NearestEigenpair z = eigenpair_near(loop.form, predicted, kEigenpairResidual * norm);
  // A real eigenvalue reached from a complex prediction (a divergence: the pair has met on the
  // real axis) keeps an imaginary part of rounding size; refined in real arithmetic it is real.
  if (z.converged && z.value.imag() != 0.0 && std::abs(z.value.imag()) <= kEigenpairResidual * norm)
    z = eigenpair_near(loop.form, z.value.real(), kEigenpairResidual * norm);
  if (!(z.converged && excess(z.value, domain) > kDecisiveExcess * norm)) return std::nullopt;
  z.vector = loop_vector(loop, z.vector);
  return z;
}

}  // namespace

LoopStability loop_stability(const TruthPlant& truth, control::GainSchedule* schedule, double F,
                             TimeDomain domain) {
  return spectrum_at(truth, schedule, F, domain).stability;
}

std::optional<std::complex<double>> unstable_eigenvalue_near(const TruthPlant& truth, control::GainSchedule* schedule,
                                                             double F, int plane, std::complex<double> predicted,
                                                             TimeDomain domain) {
  const ReducedLoop loop = reduced_loop(truth, schedule, F, plane, domain, Eigen::VectorXd());
  const std::optional<NearestEigenpair> z = proven_unstable(loop, predicted, domain);
  if (!z) return std::nullopt;
  return z->value;
}

namespace {

// The critical mode at F from the spectrum there: the eigenvector of the critical eigenvalue by
// inverse iteration on the loop matrix of its plane (numerics/inverse_iteration.h; several times cheaper
// than Eigen's EigenSolver with vectors, which remains the fallback should the residual say the
// iteration failed), then its modal participation.
// `spectrum` carries its critical plane's reduced loop (spectrum_at with a balancing, or a proof).
CriticalMode mode_of(const TruthPlant& truth, const control::ControllerParameters& c, double F, TimeDomain domain,
                     const Spectrum& spectrum) {
  const int p = spectrum.stability.critical_plane;
  const int n = truth.planes[p].states;
  const ReducedLoop& loop = spectrum.critical_loop.value();
  const Eigen::MatrixXd& L = loop.L;
  CriticalMode m;
  m.load_N = F;
  m.plane = p;
  m.eigenvalue = spectrum.critical;
  Eigen::VectorXcd vector = spectrum.critical_vector.size() == L.rows()
                                ? spectrum.critical_vector
                                : loop_vector(loop, eigenvector_for(loop.form, m.eigenvalue));
  const double residual = (L.cast<std::complex<double>>() * vector - m.eigenvalue * vector).norm();
  if (!(residual <= 1e-9 * L.cwiseAbs().colwise().sum().maxCoeff())) {
    const Eigen::EigenSolver<Eigen::MatrixXd> es(L, true);
    Eigen::Index k = 0;
    (es.eigenvalues().array() - m.eigenvalue).abs().minCoeff(&k);
    vector = es.eigenvectors().col(k);
  }
  const double T = 1.0 / c.sample_rate_Hz;
  if (domain == TimeDomain::discrete) {
    m.frequency_Hz = std::abs(std::arg(m.eigenvalue)) / (2 * std::numbers::pi * T);
    m.growth_rate_per_s = std::log(std::abs(m.eigenvalue)) / T;
  } else {
    m.frequency_Hz = std::abs(m.eigenvalue.imag()) / (2 * std::numbers::pi);
    m.growth_rate_per_s = m.eigenvalue.real();
  }
  // Modal participation in the unloaded modes of the truth plane (scaled velocity part).
  const PlanarPlant& plant = truth.planes[p];
  const model::PlaneModes modes = model::plane_modes_dense(truth.model->planes[p]);
  const Eigen::MatrixXd M(truth.model->planes[p].M);
  const Eigen::VectorXcd v = vector.head(n).cwiseProduct(plant.scale.cast<std::complex<double>>());
  const int dofs = plant.dofs;
  const Eigen::MatrixXcd PhiM = (modes.shapes.transpose() * M).cast<std::complex<double>>();
  const Eigen::VectorXcd q = PhiM * v.head(dofs);
  const Eigen::VectorXcd qd = PhiM * v.segment(dofs, dofs);
  Eigen::VectorXd energy(q.size());
  for (int j = 0; j < q.size(); ++j)
    energy(j) = std::norm(q(j)) * modes.omega_rad_per_s(j) * modes.omega_rad_per_s(j) + std::norm(qd(j));
  Eigen::Index j = 0;
  const double total = energy.sum();
  energy.maxCoeff(&j);
  m.structural_mode = static_cast<int>(j) + 1;
  m.structural_fraction = total > 0 ? energy(j) / total : 0.0;
  m.controller_dominated = !(total > 0);
  return m;
}

}  // namespace

CriticalMode critical_mode(const TruthPlant& truth, control::GainSchedule* schedule,
                           const control::ControllerParameters& c, double F, TimeDomain domain) {
  // Each loop balanced by its own scaling (an empty Balancing: reduced_loop) and reduced to
  // Hessenberg form, which the eigenvector then reuses (mode_of).
  const Balancing own;
  return mode_of(truth, c, F, domain, spectrum_at(truth, schedule, F, domain, &own));
}

StabilityBoundary stability_boundary(const TruthPlant& truth, control::GainSchedule* schedule,
                                     const control::ControllerParameters& c, const BoundaryOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  StabilityBoundary b;
  // One balancing per plane for all of the search's loops: that of the loop at the start load.
  // (A plane that only a later load needs, where the controller's plane gains part, balances
  // each of its loops by their own scaling: reduced_loop.)
  Balancing balancing;
  for (int p = 0; p < planes_of(truth, schedule, o.F_start_N, o.domain); ++p) {
    int n = 0;
    balancing[p] = balancing_scale(closed_loop_matrix(truth, schedule, o.F_start_N, p, o.domain, n));
  }
  auto at = [&](double F) {
    ++b.evaluations;
    return spectrum_at(truth, schedule, F, o.domain, &balancing, std::nullopt, 0, /*decide=*/true);
  };
  // At the lowest load known to be unstable: its whole spectrum, or (shortcut) only the
  // eigenvalue that proved it unstable.
  Spectrum s_hi;
  auto finish = [&](double F_stable, double F_unstable) {
    b.F_max_eigen_N = F_stable;
    if (std::isnan(b.F_crossing_N)) b.F_crossing_N = F_stable;
    if (b.status != BoundaryStatus::stable_to_end) b.mode = mode_of(truth, c, F_unstable, o.domain, s_hi);
    b.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return b;
  };
  double lo = o.F_start_N;
  Spectrum s_lo = at(lo);
  if (!(g_of(s_lo, o.domain) < 0)) {
    b.status = BoundaryStatus::unstable_at_start;
    s_hi = s_lo;
    return finish(o.F_start_N, o.F_start_N);
  }
  std::vector<double> scan;
  for (double F = o.F_start_N + o.scan_step_N; F < o.F_end_N; F += o.scan_step_N) scan.push_back(F);
  for (double F : c.schedule.design_loads_N)
    if (F > o.F_start_N && F < o.F_end_N) scan.push_back(F);
  if (schedule)
    for (double F : control::loads_before_gain_jumps(c.schedule))
      if (F > o.F_start_N && F < o.F_end_N) scan.push_back(F);
  scan.push_back(o.F_end_N);
  std::sort(scan.begin(), scan.end());
  double hi = NAN;
  scan.erase(std::remove_if(scan.begin(), scan.end(), [&](double F) { return F <= lo; }), scan.end());
  scan.erase(std::unique(scan.begin(), scan.end()), scan.end());
  const size_t batch_size = static_cast<size_t>(std::max(1, o.threads));
  for (size_t i = 0; i < scan.size() && std::isnan(hi); i += batch_size) {
    const size_t count = std::min(batch_size, scan.size() - i);
    std::vector<Spectrum> batch(count);
    std::vector<std::exception_ptr> errors(count);  // an error counts where the serial scan would meet it
    if (count == 1) {
      batch[0] = spectrum_at(truth, schedule, scan[i], o.domain, &balancing, std::nullopt, 0, /*decide=*/true);
    } else {
      if (schedule)
        for (size_t k = 0; k < count; ++k) schedule->controller(scan[i + k], o.domain);  // fill the cache first
#pragma omp parallel for schedule(static, 1) num_threads(static_cast<int>(count))
      for (size_t k = 0; k < count; ++k) {
        try {
          batch[k] = spectrum_at(truth, schedule, scan[i + k], o.domain, &balancing, std::nullopt, 0,
                                 /*decide=*/true);
        } catch (...) {
          errors[k] = std::current_exception();
        }
      }
    }
    for (size_t k = 0; k < count; ++k) {
      if (errors[k]) std::rethrow_exception(errors[k]);
      ++b.evaluations;
      Spectrum& s = batch[k];
      if (g_of(s, o.domain) < 0) {
        lo = scan[i + k];
        s_lo = std::move(s);
      } else {
        hi = scan[i + k];
        s_hi = std::move(s);
        break;
      }
    }
  }
  if (std::isnan(hi)) {
    b.status = BoundaryStatus::stable_to_end;
    return finish(o.F_end_N, o.F_end_N);
  }
  // Narrow [lo, hi] to the tolerance by safeguarded false position on h, the measure of the
  // eigenvalue that is unstable at hi, followed to the trial loads. (Not on g itself: on the
  // stable side g is held just below 0 by the lightly damped modes, not by the eigenvalue that
  // crosses, so g is flat there.) Each trial is decided by the whole spectrum (g), so the
  // bracket is always right; h only chooses where to look. A trial is put 0.4 tolerance past
  // the false-position root, towards the far end of the bracket, so that an accurate root
  // closes the bracket in two steps; the Illinois rule halves a retained end's value. A step
  // that did not halve the bracket is followed by a bisection, which bounds the count by twice
  // bisection's (plus one, below); that is what happens where h is flat (a divergence whose
  // eigenvalue pair meets on the real axis: the pair's modulus does not change below the
  // meeting load). Once per search an unstable false-position trial that did not halve the
  // bracket but landed near the root is followed by false position instead: where g at the
  // trial is at most kNearRoot of |h| at the end it kept (under a linear h the root then lies
  // within 1 % of the width of the trial; on the stable side h can be as small far from the
  // root, held just below 0 by a lightly damped mode). Why: the default design's root estimate
  // misses by ~0.3 N of the 0.5 N tolerance (a trial 0.2 N past it falls on the unstable side),
  // and a bisection there would spend a whole spectrum 105 N away. Same bracket and tolerance as plain
  // bisection; the default design needs 3 instead of 10 evaluations from a 500 N bracket, the
  // passive beam about as many as bisection. Like bisection, it finds
  // one crossing in the bracket, not necessarily the first when the loop is unstable in a window
  // inside it and stable again above (stability.h; README, f_c = 50 Hz).
  //
  // Every trial is first tested by the shortcut (stability.h): the eigenvalue nearest to the
  // predicted crossing eigenvalue, by inverse iteration on the loop's Hessenberg form; if it
  // lies decisively outside, that proves the trial unstable and the QR algorithm is not needed.
  // Otherwise (a stable trial, which only the whole spectrum can prove) the whole spectrum of
  // the same form decides.
  // z_lo: the eigenvalue at lo nearest to the one that is critical at hi (in its plane); h_lo its
  // excess.
  std::complex<double> z_lo;
  auto h_at_lo = [&] {
    z_lo = followed(s_lo, s_hi.stability.critical_plane, s_hi.critical);
    return excess(z_lo, o.domain);
  };
  double h_lo = h_at_lo();
  double f_lo = h_lo, f_hi = g_of(s_hi, o.domain);  // false-position values (Illinois-scaled)
  int kept = 0;                     // -1: hi was kept in the last step (lo moved), +1: lo kept
  // The first step bisects: over a whole scan step the eigenvalue nearest the reference at lo
  // need not be the one that crosses.
  double previous_width = 0;
  bool last_false_position = false, near_root_used = false;
  while (hi - lo > o.tolerance_N) {
    const double width = hi - lo;
    double t = 0.5 * (lo + hi);
    // (A bisection halves the bracket; a relative slack keeps rounding from deciding that.)
    const bool halved = width <= 0.5 * previous_width * (1 + 1e-9);
    // h at the last trial and at the end the last step kept (unscaled).
    const double h_hi = g_of(s_hi, o.domain);
    const double h_trial = kept == +1 ? h_hi : h_lo, h_kept = kept == +1 ? h_lo : h_hi;
    const bool near_root = !halved && !near_root_used && last_false_position && kept == +1 &&
                           std::abs(h_trial) <= kNearRoot * std::abs(h_kept);
    const bool false_position =
        (halved || near_root) && f_hi > f_lo && std::isfinite(f_lo) && std::isfinite(f_hi);
    near_root_used = near_root_used || (near_root && false_position);
    last_false_position = false_position;
    if (false_position) {
      const double r = lo + (-f_lo) / (f_hi - f_lo) * width;
      t = r - lo > hi - r ? r - 0.4 * o.tolerance_N : r + 0.4 * o.tolerance_N;
      t = std::clamp(t, lo + 0.1 * o.tolerance_N, hi - 0.1 * o.tolerance_N);
    }
    previous_width = width;
    ++b.narrowing_evaluations;
    // The shortcut on every trial: the loop is reduced to Hessenberg form first, which the whole
    // spectrum needs anyway, so a proof that fails costs only its O(n^2) solves. The predicted
    // eigenvalue comes from false position's own (Illinois-scaled) line at the trial, also for a
    // bisection trial: far from the root the prediction is poor, but the proof needs only some
    // unstable eigenvalue, and the Rayleigh quotient finds one near the one unstable at hi.
    std::optional<NearestEigenpair> proof;
    std::optional<ReducedLoop> loop;
    if (o.single_eigenvalue_shortcut && std::isfinite(f_lo) && std::isfinite(f_hi)) {
      const double u = (t - lo) / width;
      const std::complex<double> predicted =
          predicted_eigenvalue(z_lo, s_hi.critical, u, f_lo + u * (f_hi - f_lo), o.domain);
      const int plane = s_hi.stability.critical_plane;
      loop = reduced_loop(truth, schedule, t, plane, o.domain, balancing[plane]);
      proof = proven_unstable(*loop, predicted, o.domain);
      if (proof) ++b.narrowing_by_one_eigenvalue;
    }
    ++b.evaluations;
    Spectrum s;
    if (proof) {
      s.critical = proof->value;
      s.critical_vector = std::move(proof->vector);
      s.critical_loop = std::move(loop);
      s.stability.critical_plane = s_hi.stability.critical_plane;
      s.stability.radius_or_abscissa = o.domain == TimeDomain::discrete ? std::abs(s.critical) : s.critical.real();
      s.stability.stable = false;
    } else {
      // The critical plane first (its reduction reused); if it is unstable, the other is not needed.
      s = spectrum_at(truth, schedule, t, o.domain, &balancing, std::move(loop), s_hi.stability.critical_plane,
                      /*decide=*/true);
    }
    if (g_of(s, o.domain) < 0) {
      lo = t;
      s_lo = std::move(s);
      h_lo = h_at_lo();
      f_lo = h_lo;
      if (kept == -1) f_hi *= 0.5;
      kept = -1;
    } else {
      hi = t;
      s_hi = std::move(s);
      f_hi = g_of(s_hi, o.domain);
      // Follow the new reference at lo too (its spectrum is kept; no new evaluation).
      h_lo = h_at_lo();
      f_lo = kept == +1 ? 0.5 * h_lo : h_lo;
      kept = +1;
    }
  }
  // Continuous estimate inside the final bracket: h interpolated linearly (the optimizer's
  // objective; continuous in the design where a decision flips, as both brackets then end at
  // the trial load).
  const double h_hi = g_of(s_hi, o.domain);
  b.F_crossing_N = h_hi > h_lo ? std::clamp(lo + (-h_lo) / (h_hi - h_lo) * (hi - lo), lo, hi) : lo;
  return finish(lo, hi);
}

}  // namespace buckle::simulate
