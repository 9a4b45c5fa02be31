#include "engine/control/gain_schedule.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace buckle::control {

double basis_load_for(const ModalBasisParameters& basis, double F, double F_cr) {
  switch (basis.mode) {
    case BasisMode::unloaded: return 0.0;
    case BasisMode::fixed: return basis.load_N;
    case BasisMode::schedule: return std::min(F, basis.cap_fraction * F_cr);
  }
  return 0.0;
}

SchedulePoint design_point(const DesignPlant& plant, const ControllerParameters& p, double F) {
  const double F_b = basis_load_for(p.modal_basis, F, plant.F_cr_N);
  return design_point_on(reduce(plant, compute_modal_basis(plant, F_b)), p, F);
}

SchedulePoint design_point_on(ReducedModel reduced, const ControllerParameters& p, double F) {
  SchedulePoint s;
  s.load_N = F;
  s.reduced = std::move(reduced);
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
  return s;
}

GainSchedule::GainSchedule(std::shared_ptr<const DesignPlant> plant, const ControllerParameters& p)
    : plant_(std::move(plant)), parameters_(p) {
  for (double F : p.schedule.design_loads_N) points_.push_back(design_point(*plant_, p, F));
}

double GainSchedule::switch_load(double F) const {
  const double step = parameters_.schedule.switch_step_N;
  return step * std::floor(F / step + 1e-9);
}

std::vector<double> loads_before_gain_jumps(const ScheduleParameters& schedule) {
  std::vector<double> loads = schedule.design_loads_N;
  std::sort(loads.begin(), loads.end());
  const double step = schedule.switch_step_N;
  std::vector<double> out;
  for (size_t i = 1; i < loads.size(); ++i) {
    if (schedule.rule == SwitchingRule::below) {
      // F_s = loads[i] is the first switch load on the new gain.
      out.push_back(step * std::ceil(loads[i] / step - 1e-9) - step);
    } else if (schedule.rule == SwitchingRule::nearest) {
      // A tie (F_s half way) keeps the lower design load: the last old F_s is at or below it.
      out.push_back(step * std::floor(0.5 * (loads[i - 1] + loads[i]) / step + 1e-9));
    }
  }
  return out;
}

const Gain& GainSchedule::strain_gain(double measured_load_N) {
  const double step = parameters_.schedule.switch_step_N;
  const long long index = static_cast<long long>(std::floor(measured_load_N / step + 1e-9));
  if (auto it = cache_.find(index); it != cache_.end()) return it->second;
  const double F = index * step;
  Gain G;
  const size_t n = points_.size();
  // Position of F among the design loads: hi = first point with load > F.
  size_t hi = 0;
  while (hi < n && points_[hi].load_N <= F) ++hi;
  switch (parameters_.schedule.rule) {
    case SwitchingRule::below:
      G = points_[hi == 0 ? 0 : hi - 1].strain_gain;
      break;
    case SwitchingRule::nearest: {
      size_t best = 0;
      for (size_t i = 1; i < n; ++i)
        if (std::abs(points_[i].load_N - F) < std::abs(points_[best].load_N - F)) best = i;
      G = points_[best].strain_gain;
      break;
    }
    case SwitchingRule::interpolate:
      if (hi == 0)
        G = points_[0].strain_gain;
      else if (hi == n)
        G = points_[n - 1].strain_gain;
      else {
        const SchedulePoint& a = points_[hi - 1];
        const SchedulePoint& b = points_[hi];
        const double w = (F - a.load_N) / (b.load_N - a.load_N);
        G = (1.0 - w) * a.strain_gain + w * b.strain_gain;
      }
      break;
    case SwitchingRule::recompute: {
      // The reduced model depends on F only through the basis load: reuse a design point's
      // when it has the same one (always for the unloaded and fixed bases), which gives the
      // same bits as reducing afresh and saves the eigensolver (~0.5 ms per switch).
      const double F_b = basis_load_for(parameters_.modal_basis, F, plant_->F_cr_N);
      const auto same_basis = std::find_if(points_.begin(), points_.end(), [&](const SchedulePoint& pt) {
        return pt.reduced.basis_load_N == F_b;
      });
      G = same_basis != points_.end() ? design_point_on(same_basis->reduced, parameters_, F).strain_gain
                                      : design_point(*plant_, parameters_, F).strain_gain;
      break;
    }
  }
  return cache_.emplace(index, G).first->second;
}

}  // namespace buckle::control
