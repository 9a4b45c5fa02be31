#pragma once
// Shared fixtures of the engine/simulate tests (tests/simulate/*_test.cc): the paper model
// (Table 1, N = 35, built once per test binary), truth plants over a load interval, the gain
// schedule, and one ramp run with its trace kept in memory. Everything here mirrors
// engine/evaluation/evaluate.cc (which simulate_tests does not link) in a few lines, so the tests
// exercise engine/simulate exactly as `buckle simulate` / `buckle stability` do.

#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "engine/control/controller_kinds.h"
#include "engine/control/controller_parameters.h"
#include "engine/control/gain_schedule.h"
#include "engine/control/sampled_controller.h"
#include "engine/model/beam_column_parameters.h"
#include "engine/model/structural_model.h"
#include "engine/simulate/closed_loop.h"
#include "engine/simulate/stability.h"
#include "engine/simulate/truth_plant.h"
#include "tests/support/uniform_random.h"

namespace buckle::simulate::test_support {

// Machine epsilon, for round-off tolerances.
inline constexpr double kEps = 2.220446049250313e-16;

inline model::BeamColumnParameters paper_parameters(int nodes = 35) {
  model::BeamColumnParameters p;
  p.nodes = nodes;
  return p;
}

// The paper model with every default, built once.
inline std::shared_ptr<const model::StructuralModel> paper_model() {
  static const std::shared_ptr<const model::StructuralModel> m =
      std::make_shared<const model::StructuralModel>(model::build_structural_model(paper_parameters()));
  return m;
}

inline std::shared_ptr<const model::StructuralModel> small_model(int nodes) {
  return std::make_shared<const model::StructuralModel>(model::build_structural_model(paper_parameters(nodes)));
}

using ::buckle::test::Uniform;  // tests/support/uniform_random.h

// One ramp study: what the [model] (fixed: the paper model unless `model` is set), [load],
// [imperfection], [controller] and [simulation] tables of a study file hold.
struct RampCase {
  std::shared_ptr<const model::StructuralModel> model;  // null = paper_model()
  LoadRamp load;
  model::ImperfectionParameters imperfection;  // paper: 2 N at 234 deg
  control::ControllerParameters controller;    // kind none = passive
  SimulationParameters simulation;

  const model::StructuralModel& truth_model() const { return model ? *model : *paper_model(); }
  std::shared_ptr<const model::StructuralModel> model_ptr() const { return model ? model : paper_model(); }
  double T() const { return 1.0 / controller.sample_rate_Hz; }
  int lift() const { return lift_for(simulation.load_segment_N, load.ramp_rate_N_per_s, T()); }
};

// As study::build_truth. Truth plants are read-only once built (truth_plant.h), so the tests
// share them: building a family of the paper model costs about as much as a controlled ramp
// (README, Performance), and many tests run several ramps on one plant.
inline std::shared_ptr<const TruthPlant> shared_truth_plant(const RampCase& c) {
  using Key = std::tuple<const void*, double, int, double, int, double, double, bool, double, double, double, bool>;
  static std::map<Key, std::shared_ptr<const TruthPlant>> cache;
  const bool family = c.simulation.integrator == Integrator::exact;
  const LoopHardware h = loop_hardware(c.controller, c.simulation);
  const Key key{c.model_ptr().get(), c.T(), c.lift(), h.actuator_bandwidth_Hz, h.filter_order, h.filter_cutoff_Hz,
                h.delay_samples, h.strokes, c.load.start_N, c.load.end_N, c.simulation.family_tolerance, family};
  auto& slot = cache[key];
  if (!slot)
    slot = std::make_shared<const TruthPlant>(build_truth_plant(c.model_ptr(), c.T(), c.lift(),
                                                                h, c.load.start_N,
                                                                c.load.end_N, c.simulation.family_tolerance, family));
  return slot;
}
inline const TruthPlant& truth_plant(const RampCase& c) { return *shared_truth_plant(c); }

// As study::build_schedule, with the truth model as design model. Null for kind none.
inline std::shared_ptr<control::GainSchedule> schedule(const RampCase& c) {
  if (!control::has_controller(c.controller)) return nullptr;
  return std::make_shared<control::GainSchedule>(c.model_ptr(), c.controller);
}

inline RampSetup ramp_setup(const RampCase& c) {
  RampSetup s;
  s.ramp = c.load;
  s.imperfection = c.imperfection;
  s.admissible_deflection_m = c.truth_model().fe.parameters.admissible_deflection_m;
  s.sample_period_s = c.T();
  s.simulation = c.simulation;
  s.actuator = c.controller.actuator;
  s.sensor = c.controller.sensor;
  return s;
}

struct RampRun {
  RampResult result;
  std::vector<TraceSample> trace;
};

// Runs the ramp of `c` on `truth` (passive for kind none), keeping the trace if asked.
inline RampRun run_ramp(const RampCase& c, const TruthPlant& truth, bool keep_trace = false) {
  RampRun run;
  std::shared_ptr<control::GainSchedule> gains = schedule(c);
  std::unique_ptr<control::SampledController> controller;
  if (gains) controller = std::make_unique<control::SampledController>(c.controller, gains);
  TraceSink sink;
  if (keep_trace) sink = [&run](const TraceSample& s) { run.trace.push_back(s); };
  run.result = simulate_ramp(truth, controller.get(), ramp_setup(c), sink);
  return run;
}

inline RampRun run_ramp(const RampCase& c, bool keep_trace = false) {
  return run_ramp(c, truth_plant(c), keep_trace);
}

// The stability boundary of `c` over its load interval (as `buckle stability`).
inline StabilityBoundary boundary(const RampCase& c, const TruthPlant& truth,
                                  TimeDomain domain = TimeDomain::discrete, double tolerance_N = 0.5) {
  std::shared_ptr<control::GainSchedule> gains = schedule(c);
  BoundaryOptions o;
  o.F_start_N = c.load.start_N;
  o.F_end_N = c.load.end_N;
  o.tolerance_N = tolerance_N;
  o.domain = domain;
  return stability_boundary(truth, gains.get(), c.controller, o);
}

inline RampCase passive_case() {
  RampCase c;
  c.controller.kind = control::ControllerKind::none;
  return c;
}

inline RampCase controlled_case() { return RampCase{}; }

inline double midspan(const TraceSample& s) { return std::hypot(s.v_c_m, s.w_c_m); }

}  // namespace buckle::simulate::test_support
