#include "engine/simulate/loop_margins.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "engine/model/modal_analysis.h"
#include "engine/numerics/dense_eigenvalues.h"
#include "engine/numerics/hessenberg.h"
#include "engine/numerics/input_delay.h"
#include "engine/numerics/zoh_exponential.h"

namespace buckle::simulate {
namespace {

using cd = std::complex<double>;

// Frequency grid and refinement of the sensitivity peak (loop_margins.h).
constexpr int kLogPoints = 400;
constexpr double kLowestHz = 0.1;
constexpr double kNearCircle = 0.3;
constexpr double kAngleTolerance = 1e-6;
constexpr double kRefineShare = 0.5;
// Gain margin: scan ratio, limits, relative bisection width.
constexpr double kGainStep = 1.05;
constexpr double kGainMax = 10.0, kGainMin = 0.01;
constexpr double kGainTolerance = 1e-3;
// Extra delay: scan step, limit, bisection width [samples].
constexpr double kDelayStep = 0.1, kDelayMax = 4.0, kDelayTolerance = 0.005;
// meets_margins: the largest gain ratio between tested gains.
constexpr double kGainCheckStep = 1.05;

bool planes_same(const TruthPlant& truth, control::GainSchedule& schedule, double F) {
  return truth.model->planes_identical && control::planes_identical(schedule.controller(F));
}

// K(z) [2 x 2] of the law.
Eigen::Matrix2cd law_response(const control::StateSpace& law, cd z) {
  const int m = law.states();
  Eigen::Matrix2cd K = law.D.cast<cd>();
  if (m > 0) {
    const Eigen::MatrixXcd R = z * Eigen::MatrixXcd::Identity(m, m) - law.A.cast<cd>();
    K += law.C.cast<cd>() * R.partialPivLu().solve(law.B.cast<cd>());
  }
  return K;
}

double sigma_max(const Eigen::Matrix2cd& S) {
  return Eigen::JacobiSVD<Eigen::Matrix2cd>(S).singularValues()(0);
}

// P(z) on E's Hessenberg form: P = C Q (zI - H)^-1 Q^T G.
class PlantResponse {
 public:
  explicit PlantResponse(const LoopParts& parts) : form_(hessenberg_form(parts.E)) {
    const int n = form_.size();
    Eigen::MatrixXd Q(n, n);
    for (int j = 0; j < n; ++j) Q.col(j) = times_Q(form_, Eigen::VectorXcd::Unit(n, j)).real();
    CQ_ = (parts.C * Q).cast<cd>();
    QtG_ = (Q.transpose() * parts.G).cast<cd>();
  }
  Eigen::Matrix2cd at(cd z) const {
    const ShiftedHessenbergLU<cd> lu(form_, z);
    Eigen::MatrixXcd X(QtG_.rows(), 2);
    for (int k = 0; k < 2; ++k) X.col(k) = -lu.solve(QtG_.col(k));  // (zI - H)^-1 = -(H - zI)^-1
    return CQ_ * X;
  }

 private:
  HessenbergForm form_;
  Eigen::MatrixXcd CQ_, QtG_;
};

double sensitivity_at(const PlantResponse& P, const control::StateSpace& law, double theta) {
  const cd z = std::polar(1.0, theta);
  const Eigen::Matrix2cd KP = law_response(law, z) * P.at(z);
  const Eigen::Matrix2cd S = (Eigen::Matrix2cd::Identity() - KP).inverse();
  return sigma_max(S);
}

bool stable_at_gain(const LoopParts& parts, double g) { return spectral_radius(scaled_loop_matrix(parts, g)) < 1.0; }

// The loop parts with the plant's delay replaced by `delay_samples` (exact, input_delay.h).
LoopParts delayed_parts(const PlanarPlant& plant, const control::StateSpace& law, const ZeroOrderHold& base,
                        const Eigen::MatrixXd& A, double T, double delay_samples) {
  LoopParts p;
  p.law = law;
  const Eigen::MatrixXd C = plant.C_out.topRows(2);
  if (numerics::delay_buffers(delay_samples) == 0) {
    p.E = base.E;
    p.G = base.G;
    p.C = C;
    return p;
  }
  const double f = numerics::delay_fraction(delay_samples);
  const Eigen::MatrixXd late =
      f > 0 ? zero_order_hold(A, plant.B.leftCols(2), (1.0 - f) * T).G : Eigen::MatrixXd();
  numerics::DelayedHold h = numerics::delay_inputs(base.E, base.G, late, 2, delay_samples);
  p.E = std::move(h.E);
  p.G = std::move(h.G);
  p.C = numerics::delayed_outputs(C, 2, delay_samples);
  return p;
}

}  // namespace

LoopParts loop_parts(const TruthPlant& truth, control::GainSchedule& schedule, double F, int p) {
  const FrozenPlant f = frozen_plant(truth, p, F, TimeDomain::discrete);
  LoopParts parts;
  parts.E = f.A;
  parts.G = f.B;
  parts.C = truth.planes[p].discrete_outputs().topRows(2);
  parts.law = control::composed(schedule.controller(F, TimeDomain::discrete).planes[p]);
  return parts;
}

Eigen::MatrixXd scaled_loop_matrix(const LoopParts& s, double g) {
  const int n = static_cast<int>(s.E.rows()), m = s.law.states();
  Eigen::MatrixXd L(n + m, n + m);
  L.topLeftCorner(n, n) = s.E;
  L.topLeftCorner(n, n).noalias() += g * s.G * (s.law.D * s.C);
  L.topRightCorner(n, m).noalias() = g * s.G * s.law.C;
  L.bottomLeftCorner(m, n).noalias() = s.law.B * s.C;
  L.bottomRightCorner(m, m) = s.law.A;
  return L;
}

double spectral_radius(const Eigen::MatrixXd& L) { return dense_eigenvalues(L).cwiseAbs().maxCoeff(); }

Eigen::Matrix2cd input_sensitivity_direct(const LoopParts& s, double theta) {
  const cd z = std::polar(1.0, theta);
  const int n = static_cast<int>(s.E.rows());
  const Eigen::MatrixXcd R = z * Eigen::MatrixXcd::Identity(n, n) - s.E.cast<cd>();
  const Eigen::Matrix2cd P = s.C.cast<cd>() * R.partialPivLu().solve(s.G.cast<cd>());
  return (Eigen::Matrix2cd::Identity() - law_response(s.law, z) * P).inverse();
}

SensitivityPeak input_sensitivity_peak(const LoopParts& parts, double T, double stop_above) {
  const PlantResponse P(parts);
  SensitivityPeak out;
  std::vector<double> grid;
  const double lo = 2 * std::numbers::pi * kLowestHz * T, hi = std::numbers::pi;
  for (int k = 0; k < kLogPoints; ++k) grid.push_back(lo * std::pow(hi / lo, k / double(kLogPoints - 1)));
  const Eigen::VectorXcd ev = dense_eigenvalues(scaled_loop_matrix(parts, 1.0));
  for (int k = 0; k < ev.size(); ++k) {
    const double r = std::abs(ev(k));
    if (ev(k).imag() < 0 || r <= kNearCircle) continue;
    const double a = std::arg(ev(k)), w = std::max(1.0 - r, 1e-9);
    for (double d : {0.0, -0.5, 0.5, -1.0, 1.0, -2.0, 2.0}) {
      const double t = a + d * w;
      if (t > 0 && t <= hi) grid.push_back(t);
    }
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  std::vector<double> value(grid.size());
  auto record = [&](double theta, double v) {
    ++out.evaluations;
    if (v > out.peak) {
      out.peak = v;
      out.frequency_Hz = theta / (2 * std::numbers::pi * T);
    }
    return v;
  };
  for (size_t i = 0; i < grid.size(); ++i) {
    value[i] = record(grid[i], sensitivity_at(P, parts.law, grid[i]));
    if (out.peak > stop_above) return out;
  }
  // Golden-section refinement of the local maxima within kRefineShare of the largest.
  const double top = out.peak;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (size_t i = 0; i < grid.size(); ++i) {
    const bool left = i == 0 || value[i] >= value[i - 1];
    const bool right = i + 1 == grid.size() || value[i] >= value[i + 1];
    if (!(left && right) || value[i] < kRefineShare * top) continue;
    double a = i == 0 ? grid[i] : grid[i - 1], b = i + 1 == grid.size() ? grid[i] : grid[i + 1];
    double c = b - phi * (b - a), d = a + phi * (b - a);
    double fc = record(c, sensitivity_at(P, parts.law, c)), fd = record(d, sensitivity_at(P, parts.law, d));
    while (b - a > kAngleTolerance) {
      if (fc > fd) {
        b = d; d = c; fd = fc;
        c = b - phi * (b - a);
        fc = record(c, sensitivity_at(P, parts.law, c));
      } else {
        a = c; c = d; fc = fd;
        d = a + phi * (b - a);
        fd = record(d, sensitivity_at(P, parts.law, d));
      }
      if (out.peak > stop_above) return out;
    }
  }
  return out;
}

GainInterval gain_margin_interval(const LoopParts& parts) {
  GainInterval gi;
  if (!stable_at_gain(parts, 1.0)) return gi;
  auto bisect = [&](double stable, double unstable) {
    while (std::abs(unstable - stable) > kGainTolerance * std::max(stable, unstable)) {
      const double mid = 0.5 * (stable + unstable);
      (stable_at_gain(parts, mid) ? stable : unstable) = mid;
    }
    return stable;
  };
  double g = 1.0;
  gi.hi = INFINITY;
  while (g < kGainMax) {
    const double next = std::min(g * kGainStep, kGainMax);
    if (!stable_at_gain(parts, next)) {
      gi.hi = bisect(g, next);
      break;
    }
    g = next;
  }
  g = 1.0;
  gi.lo = 0.0;  // stable down to kGainMin (at g = 0 the law's integrators sit on the unit circle)
  while (g > kGainMin) {
    const double next = std::max(g / kGainStep, kGainMin);
    if (!stable_at_gain(parts, next)) {
      gi.lo = bisect(g, next);
      break;
    }
    g = next;
  }
  return gi;
}

double extra_delay_tolerated(const PlanarPlant& plant, const control::StateSpace& law, double F, double T) {
  const Eigen::MatrixXd A = plant.system_matrix(F);
  const ZeroOrderHold base = zero_order_hold(A, plant.B.leftCols(2), T);
  auto stable = [&](double extra) {
    return stable_at_gain(delayed_parts(plant, law, base, A, T, plant.delay_samples + extra), 1.0);
  };
  if (!stable(0.0)) return 0.0;
  double ok = 0.0;
  for (double d = kDelayStep; d <= kDelayMax + 1e-12; d += kDelayStep) {
    if (!stable(d)) {
      double bad = d;
      while (bad - ok > kDelayTolerance) {
        const double mid = 0.5 * (ok + bad);
        (stable(mid) ? ok : bad) = mid;
      }
      return ok;
    }
    ok = d;
  }
  return INFINITY;
}

HigherModeProximity closest_higher_mode(const TruthPlant& truth, const LoopParts& parts, int p, double T) {
  const Eigen::MatrixXd L = scaled_loop_matrix(parts, 1.0);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(L, true);
  const PlanarPlant& plant = truth.planes[p];
  const model::PlaneModes modes = model::plane_modes_dense(truth.model->planes[p]);
  const Eigen::MatrixXd M(truth.model->planes[p].M);
  const Eigen::MatrixXcd PhiM = (modes.shapes.transpose() * M).cast<cd>();
  const int dofs = plant.dofs;
  HigherModeProximity h;
  for (int k = 0; k < es.eigenvalues().size(); ++k) {
    const cd z = es.eigenvalues()(k);
    // A structural mode's eigenvalues are complex pairs; real ones near 1 are the controller's
    // integrators (their eigenvectors' small plant parts say nothing of a mode).
    if (!(z.imag() > 0)) continue;
    const Eigen::VectorXcd v =
        es.eigenvectors().col(k).head(plant.states).cwiseProduct(plant.scale.cast<cd>());
    const Eigen::VectorXcd q = PhiM * v.head(dofs), qd = PhiM * v.segment(dofs, dofs);
    Eigen::VectorXd energy(q.size());
    for (int j = 0; j < q.size(); ++j)
      energy(j) = std::norm(q(j)) * modes.omega_rad_per_s(j) * modes.omega_rad_per_s(j) + std::norm(qd(j));
    if (!(energy.sum() > 0)) continue;
    Eigen::Index j = 0;
    energy.maxCoeff(&j);
    if (j < 2) continue;
    if (std::isnan(h.modulus) || std::abs(z) > h.modulus) {
      h.mode = static_cast<int>(j) + 1;
      h.modulus = std::abs(z);
      h.frequency_Hz = std::abs(std::arg(z)) / (2 * std::numbers::pi * T);
      h.distance = 1.0 - h.modulus;
    }
  }
  return h;
}

LoadMargins load_margins(const TruthPlant& truth, control::GainSchedule& schedule, double F) {
  LoadMargins out;
  out.load_N = F;
  const double T = truth.step_s;
  const double tau = loop_delay_s(truth.planes[0].delay_samples, T);
  for (int p = 0; p < 2; ++p) {
    if (p == 1 && planes_same(truth, schedule, F)) {  // the same loop: the same numbers
      PlaneMargins m = out.planes.front();
      m.plane = 1;
      out.planes.push_back(std::move(m));
      break;
    }
    PlaneMargins m;
    m.plane = p;
    m.channels = channel_poles_zeros(truth.planes[p], F);
    for (const ChannelPolesZeros& c : m.channels) m.sensitivity_floor = std::max(m.sensitivity_floor, sensitivity_floor(c, tau));
    const LoopParts parts = loop_parts(truth, schedule, F, p);
    m.spectral_radius = spectral_radius(scaled_loop_matrix(parts, 1.0));
    m.peak = input_sensitivity_peak(parts, T);
    m.gain = gain_margin_interval(parts);
    m.extra_delay_samples = extra_delay_tolerated(truth.planes[p], parts.law, F, T);
    m.higher = closest_higher_mode(truth, parts, p, T);
    out.planes.push_back(std::move(m));
  }
  return out;
}

bool meets_margins(const std::vector<const TruthPlant*>& truths, control::GainSchedule& schedule, double F,
                   const MarginRequirements& r, std::string* failed) {
  auto fail = [&](const char* what) {
    if (failed) *failed = what;
    return false;
  };
  // The gains tested: 1, both ends, and steps of at most kGainCheckStep between.
  std::vector<double> gains;
  if (r.gain_lo < 1.0) {
    const int k = static_cast<int>(std::ceil(std::log(1.0 / r.gain_lo) / std::log(kGainCheckStep)));
    for (int i = 1; i <= k; ++i) gains.push_back(std::pow(r.gain_lo, double(i) / k));
  }
  if (r.gain_hi > 1.0) {
    const int k = static_cast<int>(std::ceil(std::log(r.gain_hi) / std::log(kGainCheckStep)));
    for (int i = 1; i <= k; ++i) gains.push_back(std::pow(r.gain_hi, double(i) / k));
  }
  // Ends first: they fail first.
  std::sort(gains.begin(), gains.end(), [](double a, double b) { return std::abs(std::log(a)) > std::abs(std::log(b)); });
  for (const TruthPlant* truth : truths) {
    const int planes = planes_same(*truth, schedule, F) ? 1 : 2;
    for (int p = 0; p < planes; ++p) {
      const LoopParts parts = loop_parts(*truth, schedule, F, p);
      if (!stable_at_gain(parts, 1.0)) return fail("stable");
      for (double g : gains)
        if (!stable_at_gain(parts, g)) return fail("gain");
      if (std::isfinite(r.sensitivity_peak) &&
          !(input_sensitivity_peak(parts, truth->step_s, r.sensitivity_peak).peak <= r.sensitivity_peak))
        return fail("sensitivity_peak");
    }
  }
  if (failed) failed->clear();
  return true;
}

RobustBoundary robust_boundary(const std::vector<const TruthPlant*>& truths, control::GainSchedule& schedule,
                               const control::ControllerParameters& c, const MarginRequirements& r,
                               const BoundaryOptions& o) {
  RobustBoundary b;
  std::string why;
  auto ok = [&](double F) {
    ++b.evaluations;
    return meets_margins(truths, schedule, F, r, &why);
  };
  double lo = o.F_start_N;
  if (!ok(lo)) {
    b.status = BoundaryStatus::unstable_at_start;
    b.F_max_robust_N = lo;
    b.failed = why;
    return b;
  }
  std::vector<double> scan;
  for (double F = o.F_start_N + o.scan_step_N; F < o.F_end_N; F += o.scan_step_N) scan.push_back(F);
  for (double F : c.schedule.design_loads_N)
    if (F > o.F_start_N && F < o.F_end_N) scan.push_back(F);
  for (double F : control::loads_before_gain_jumps(c.schedule))
    if (F > o.F_start_N && F < o.F_end_N) scan.push_back(F);
  scan.push_back(o.F_end_N);
  std::sort(scan.begin(), scan.end());
  scan.erase(std::unique(scan.begin(), scan.end()), scan.end());
  double hi = NAN;
  for (double F : scan) {
    if (F <= lo) continue;
    if (ok(F)) {
      lo = F;
    } else {
      hi = F;
      b.failed = why;
      break;
    }
  }
  if (std::isnan(hi)) {
    b.status = BoundaryStatus::stable_to_end;
    b.F_max_robust_N = o.F_end_N;
    return b;
  }
  while (hi - lo > o.tolerance_N) {
    const double mid = 0.5 * (lo + hi);
    if (ok(mid)) {
      lo = mid;
    } else {
      hi = mid;
      b.failed = why;
    }
  }
  b.F_max_robust_N = lo;
  return b;
}

double plant_sensitivity_floor(const TruthPlant& truth, double F, double tau) {
  double f = 1.0;
  const int planes = truth.model->planes_identical ? 1 : 2;
  for (int p = 0; p < planes; ++p)
    for (const ChannelPolesZeros& c : channel_poles_zeros(truth.planes[p], F)) f = std::max(f, sensitivity_floor(c, tau));
  return f;
}

RobustCeiling robust_ceiling(const TruthPlant& truth, double tau, double peak, double F_lo, double F_hi, double step,
                             double tolerance) {
  RobustCeiling c;
  auto above = [&](double F) {
    ++c.evaluations;
    return plant_sensitivity_floor(truth, F, tau) >= peak;
  };
  if (above(F_lo)) {
    c.status = BoundaryStatus::unstable_at_start;
    c.F_N = F_lo;
    return c;
  }
  double lo = F_lo, hi = NAN;
  for (double F = F_lo + step; lo < F_hi; F = std::min(F + step, F_hi)) {
    if (above(F)) {
      hi = F;
      break;
    }
    lo = F;
  }
  if (std::isnan(hi)) {
    c.status = BoundaryStatus::stable_to_end;
    c.F_N = F_hi;
    return c;
  }
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (above(mid) ? hi : lo) = mid;
  }
  c.F_N = hi;
  return c;
}

}  // namespace buckle::simulate
