#include "engine/evaluation/robust_margins.h"

#include <cmath>
#include <vector>

namespace buckle::study {

simulate::MarginRequirements margin_requirements(const MarginParameters& m) {
  simulate::MarginRequirements r;
  if (m.sensitivity_peak > 0) r.sensitivity_peak = m.sensitivity_peak;
  if (m.gain.size() == 2) {
    r.gain_lo = m.gain[0];
    r.gain_hi = m.gain[1];
  }
  return r;
}

RobustMargins robust_margins(const EvaluationInput& in, const simulate::TruthPlant& truth,
                             control::GainSchedule* schedule, const EvaluateParameters& ev) {
  RobustMargins out;
  const MarginParameters& m = ev.margins;
  if (schedule) {
    std::vector<simulate::TruthPlant> variants;
    variants.reserve(m.zeta_higher.size());
    for (double zeta : m.zeta_higher) {
      EvaluationInput v = in;
      v.truth.damping.zeta_higher = zeta;
      variants.push_back(build_truth(v, TruthUse::frozen_load));
    }
    std::vector<const simulate::TruthPlant*> truths{&truth};
    for (const simulate::TruthPlant& t : variants) truths.push_back(&t);
    simulate::BoundaryOptions o;
    o.F_start_N = in.load.start_N;
    o.F_end_N = in.load.end_N;
    o.scan_step_N = ev.eigen_scan_step_N;
    o.tolerance_N = ev.eigen_tolerance_N;
    out.boundary = simulate::robust_boundary(truths, *schedule, in.controller, margin_requirements(m), o);
  }
  if (m.sensitivity_peak > 0) {
    const double F_cr = truth.model->F_cr_N;
    const double tau = simulate::loop_delay_s(in.controller.computation_delay_samples, truth.step_s);
    out.ceiling = simulate::robust_ceiling(truth, tau, m.sensitivity_peak, kCeilingStartOverFcr * F_cr, kCeilingRangeOverFcr * F_cr,
                                           kCeilingStepOverFcr * F_cr, ev.eigen_tolerance_N);
  }
  return out;
}

}  // namespace buckle::study
