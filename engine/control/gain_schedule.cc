#include "engine/control/gain_schedule.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace buckle::control {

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
      // F_s = loads[i] is the first switch load on the new law.
      out.push_back(step * std::ceil(loads[i] / step - 1e-9) - step);
    } else if (schedule.rule == SwitchingRule::nearest) {
      // A tie (F_s half way) keeps the lower design load: the last old F_s is at or below it.
      out.push_back(step * std::floor(0.5 * (loads[i - 1] + loads[i]) / step + 1e-9));
    }
  }
  return out;
}

namespace {

long long switch_index(double measured_load_N, double step) {
  return static_cast<long long>(std::floor(measured_load_N / step + 1e-9));
}

}  // namespace

ScheduledLaw GainSchedule::scheduled_law(double measured_load_N, TimeDomain domain) {
  if (domain == TimeDomain::continuous && !points_.front().has_continuous)
    throw DesignFailure(std::string("controller.kind = ") + std::string(kind_name(parameters_.kind)) +
                        " has no continuous analysis form (it is designed in discrete time, with the "
                        "computation delay and the zero-order hold): analyse it in the discrete domain");
  const double step = parameters_.schedule.switch_step_N;
  const long long index = switch_index(measured_load_N, step);
  const double F = static_cast<double>(index) * step;
  ScheduledLaw s;
  s.load_N = F;
  const size_t n = points_.size();
  // Position of F among the design loads: hi = first point with load > F.
  size_t hi = 0;
  while (hi < n && points_[hi].load_N <= F) ++hi;
  switch (parameters_.schedule.rule) {
    case SwitchingRule::below:
      s.a = &points_[hi == 0 ? 0 : hi - 1].law(domain);
      break;
    case SwitchingRule::nearest: {
      size_t best = 0;
      for (size_t i = 1; i < n; ++i)
        if (std::abs(points_[i].load_N - F) < std::abs(points_[best].load_N - F)) best = i;
      s.a = &points_[best].law(domain);
      break;
    }
    case SwitchingRule::interpolate:
      if (hi == 0)
        s.a = &points_[0].law(domain);
      else if (hi == n)
        s.a = &points_[n - 1].law(domain);
      else {
        const SchedulePoint& a = points_[hi - 1];
        const SchedulePoint& b = points_[hi];
        s.a = &a.law(domain);
        s.b = &b.law(domain);
        s.w = (F - a.load_N) / (b.load_N - a.load_N);
      }
      break;
    case SwitchingRule::recompute: {
      auto it = recomputed_.find(index);
      if (it == recomputed_.end()) {
        // The reduced model depends on F only through the basis load: reuse a design point's
        // when it has the same one (always for the unloaded and fixed bases), which gives the
        // same bits as reducing afresh and saves the eigensolver.
        const double F_b = basis_load_for(parameters_.modal_basis, F, plant_->F_cr_N);
        const auto same_basis = std::find_if(points_.begin(), points_.end(), [&](const SchedulePoint& pt) {
          return pt.reduced.basis_load_N == F_b;
        });
        it = recomputed_
                 .emplace(index, same_basis != points_.end() ? design_point_on(*plant_, same_basis->reduced, parameters_, F)
                                                              : design_point(*plant_, parameters_, F))
                 .first;
      }
      s.a = &it->second.law(domain);
      break;
    }
  }
  return s;
}

const LinearController& GainSchedule::controller(double measured_load_N, TimeDomain domain) {
  const long long index = switch_index(measured_load_N, parameters_.schedule.switch_step_N);
  std::map<long long, LinearController>& cache = cache_[domain == TimeDomain::discrete ? 0 : 1];
  if (auto it = cache.find(index); it != cache.end()) return it->second;
  const ScheduledLaw s = scheduled_law(measured_load_N, domain);
  LinearController law = s.b ? interpolate(*s.a, *s.b, s.w) : *s.a;
  law.load_N = s.load_N;
  return cache.emplace(index, std::move(law)).first->second;
}

}  // namespace buckle::control
