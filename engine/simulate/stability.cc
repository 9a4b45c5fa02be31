#include "engine/simulate/stability.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/control/measurement.h"
#include "engine/model/modal_analysis.h"

extern "C" void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* A, const int* lda, double* wr,
                       double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr, double* work,
                       const int* lwork, int* info);

namespace buckle::simulate {
namespace {

// Eigenvalues only, by LAPACK dgeev (balancing + Hessenberg QR; ~30 % faster than Eigen's
// EigenSolver on the 146-state closed loop). Workspace per thread.
Eigen::VectorXcd eigenvalues_only(Eigen::MatrixXd A) {
  const int n = static_cast<int>(A.rows());
  thread_local std::vector<double> work;
  const int lwork = 8 * n;
  if (static_cast<int>(work.size()) < lwork) work.resize(lwork);
  Eigen::VectorXd wr(n), wi(n);
  double dummy = 0;
  const int one = 1;
  int info = 0;
  dgeev_("N", "N", &n, A.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one, work.data(), &lwork, &info);
  if (info != 0) throw std::runtime_error("dgeev failed to converge (info " + std::to_string(info) + ")");
  Eigen::VectorXcd ev(n);
  for (int i = 0; i < n; ++i) ev(i) = {wr(i), wi(i)};
  return ev;
}

using control::ControllerKind;
using control::FirstOrderSection;

struct PlaneGains {
  Eigen::Matrix2d G_y, G_d, G_i;  // rows (u_A, u_B), cols (gauge 1, gauge 2)
};

PlaneGains plane_gains(const control::Gain& G, int p) {
  PlaneGains g;
  const int rows[2] = {p, p + 2};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      g.G_y(i, j) = G(rows[i], rows[j]);
      g.G_d(i, j) = G(rows[i], 4 + rows[j]);
      g.G_i(i, j) = G(rows[i], 8 + rows[j]);
    }
  return g;
}

// The closed-loop matrix of plane p at load F; `plant_states` receives n.
Eigen::MatrixXd closed_loop_matrix(const TruthPlant& truth, control::GainSchedule* schedule,
                                   const control::ControllerParameters& c, double F, int p,
                                   TimeDomain domain, int& plant_states) {
  const PlanarPlant& plant = truth.planes[p];
  const int n = plant.states;
  plant_states = n;
  Eigen::MatrixXd Ax, Bu;  // plant over one controller sample (discrete) or continuous
  if (domain == TimeDomain::discrete) {
    Eigen::MatrixXd EG(n, n + 3);
    if (truth.families[p] && F >= truth.families[p]->lo() && F <= truth.families[p]->hi()) {
      truth.families[p]->evaluate(F, EG);
    } else {
      const DiscretePlant d = discretize_exact(plant, F, truth.step_s);
      EG << d.E, d.G;
    }
    Ax = EG.leftCols(n);
    Bu = EG.middleCols(n, 2);
  } else {
    Ax = plant.system_matrix(F);
    Bu = plant.B.leftCols(2);
  }
  if (c.kind == ControllerKind::none || !schedule) return Ax;

  const bool discrete = domain == TimeDomain::discrete;
  const FirstOrderSection hp = discrete
      ? control::highpass_differentiator_discrete(c.highpass_cutoff_Hz, c.sample_rate_Hz)
      : control::highpass_differentiator_continuous(c.highpass_cutoff_Hz);
  const FirstOrderSection in = discrete ? control::integrator_discrete(c.sample_rate_Hz)
                                        : control::integrator_continuous();
  const bool lowpass = c.command_lowpass_Hz > 0;
  const FirstOrderSection lp = !lowpass ? FirstOrderSection{}
                               : discrete ? control::lowpass_discrete(c.command_lowpass_Hz, c.sample_rate_Hz)
                                          : control::lowpass_continuous(c.command_lowpass_Hz);
  const bool integral = c.kind == ControllerKind::integral_lqr;

  const PlaneGains g = plane_gains(schedule->strain_gain(F), p);
  const Eigen::MatrixXd C = plant.C_out.topRows(2);  // strains at the two gauges
  const Eigen::MatrixXd Kx = (g.G_y + hp.d * g.G_d + (integral ? in.d : 0.0) * g.G_i) * C;  // [2 x n]
  const Eigen::Matrix2d Kw = hp.c * g.G_d;
  const Eigen::Matrix2d Ks = in.c * g.G_i;

  const int iw = n, is = n + 2, il = n + (integral ? 4 : 2);
  const int size = il + (lowpass ? 2 : 0);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(size, size);
  // u_c = -Kx x - Kw w - Ks s
  auto add_command = [&](int row0, const Eigen::MatrixXd& into, double scale) {
    L.block(row0, 0, into.rows(), n) -= scale * into * Kx;
    L.block(row0, iw, into.rows(), 2) -= scale * into * Kw;
    if (integral) L.block(row0, is, into.rows(), 2) -= scale * into * Ks;
  };
  L.topLeftCorner(n, n) = Ax;
  if (lowpass) {
    // u = c_l l + d_l u_c;  l+ = a_l l + b_l u_c
    L.block(0, il, n, 2) = lp.c * Bu;
    add_command(0, Bu, lp.d);
    L.block(il, il, 2, 2) = lp.a * Eigen::Matrix2d::Identity();
    add_command(il, Eigen::MatrixXd::Identity(2, 2), lp.b);
  } else {
    add_command(0, Bu, 1.0);
  }
  L.block(iw, 0, 2, n) = hp.b * C;
  L.block(iw, iw, 2, 2) = hp.a * Eigen::Matrix2d::Identity();
  if (integral) {
    L.block(is, 0, 2, n) = in.b * C;
    L.block(is, is, 2, 2) = in.a * Eigen::Matrix2d::Identity();
  }
  return L;
}

double measure(const Eigen::VectorXcd& ev, TimeDomain domain, int* index = nullptr) {
  Eigen::Index k = 0;
  double v = domain == TimeDomain::discrete ? ev.cwiseAbs().maxCoeff(&k) : ev.real().maxCoeff(&k);
  if (index) *index = static_cast<int>(k);
  return v;
}

}  // namespace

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

LoopStability loop_stability(const TruthPlant& truth, control::GainSchedule* schedule,
                             const control::ControllerParameters& c, double F, TimeDomain domain) {
  LoopStability out;
  out.radius_or_abscissa = -INFINITY;
  const int planes = truth.model->planes_identical ? 1 : 2;
  for (int p = 0; p < planes; ++p) {
    int n = 0;
    const double v = measure(eigenvalues_only(closed_loop_matrix(truth, schedule, c, F, p, domain, n)), domain);
    if (v > out.radius_or_abscissa) {
      out.radius_or_abscissa = v;
      out.critical_plane = p;
    }
  }
  out.stable = domain == TimeDomain::discrete ? out.radius_or_abscissa < 1.0 : out.radius_or_abscissa < 0.0;
  return out;
}

CriticalMode critical_mode(const TruthPlant& truth, control::GainSchedule* schedule,
                           const control::ControllerParameters& c, double F, TimeDomain domain) {
  const LoopStability s = loop_stability(truth, schedule, c, F, domain);
  const int p = s.critical_plane;
  int n = 0;
  const Eigen::MatrixXd L = closed_loop_matrix(truth, schedule, c, F, p, domain, n);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(L, true);
  int k = 0;
  measure(es.eigenvalues(), domain, &k);
  CriticalMode m;
  m.load_N = F;
  m.plane = p;
  m.eigenvalue = es.eigenvalues()(k);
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
  const Eigen::VectorXcd v = es.eigenvectors().col(k).head(n).cwiseProduct(plant.scale.cast<std::complex<double>>());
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

StabilityBoundary stability_boundary(const TruthPlant& truth, control::GainSchedule* schedule,
                                     const control::ControllerParameters& c, const BoundaryOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  StabilityBoundary b;
  const bool discrete = o.domain == TimeDomain::discrete;
  // g(F) < 0 <=> stable: spectral radius - 1, or spectral abscissa.
  auto g = [&](double F) {
    ++b.evaluations;
    const double v = loop_stability(truth, schedule, c, F, o.domain).radius_or_abscissa;
    return discrete ? v - 1.0 : v;
  };
  auto finish = [&](double F_stable, double F_unstable) {
    b.F_max_eigen_N = F_stable;
    if (std::isnan(b.F_crossing_N)) b.F_crossing_N = F_stable;
    if (b.status != BoundaryStatus::stable_to_end)
      b.mode = critical_mode(truth, schedule, c, F_unstable, o.domain);
    b.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return b;
  };
  double lo = o.F_start_N;
  double g_lo = g(lo), g_hi = NAN;
  if (!(g_lo < 0)) {
    b.status = BoundaryStatus::unstable_at_start;
    return finish(o.F_start_N, o.F_start_N);
  }
  std::vector<double> scan;
  for (double F = o.F_start_N + o.scan_step_N; F < o.F_end_N; F += o.scan_step_N) scan.push_back(F);
  for (double F : c.schedule.design_loads_N)
    if (F > o.F_start_N && F < o.F_end_N) scan.push_back(F);
  if (c.kind != control::ControllerKind::none)
    for (double F : control::loads_before_gain_jumps(c.schedule))
      if (F > o.F_start_N && F < o.F_end_N) scan.push_back(F);
  scan.push_back(o.F_end_N);
  std::sort(scan.begin(), scan.end());
  double hi = NAN;
  for (double F : scan) {
    if (F <= lo) continue;
    const double v = g(F);
    if (v < 0) {
      lo = F;
      g_lo = v;
    } else {
      hi = F;
      g_hi = v;
      break;
    }
  }
  if (std::isnan(hi)) {
    b.status = BoundaryStatus::stable_to_end;
    return finish(o.F_end_N, o.F_end_N);
  }
  // Bisection. (False position does not pay here: on the stable side the spectral radius is
  // held just below 1 by the lightly damped modes, not by the eigenvalue that crosses, so g is
  // flat there and secant steps mislead.)
  while (hi - lo > o.tolerance_N) {
    const double mid = 0.5 * (lo + hi);
    const double v = g(mid);
    if (v < 0) {
      lo = mid;
      g_lo = v;
    } else {
      hi = mid;
      g_hi = v;
    }
  }
  // Continuous estimate inside the final bracket: g interpolated linearly. Where a bisection
  // decision flips (g(mid) = 0) both brackets give mid, so this is continuous in the design.
  b.F_crossing_N = std::clamp(lo + (-g_lo) / (g_hi - g_lo) * (hi - lo), lo, hi);
  return finish(lo, hi);
}

}  // namespace buckle::simulate
