#pragma once
// What `buckle model`, `design`, `stability` and `simulate` compute for a study's nominal
// sample, and their JSON objects (without buckle_version and schema, which the CLI adds): one
// place for the CLI (engine/cli/cmd_*.cc) and the Python module (python/), so both give the
// same keys and values. The keys are listed in docs/ARCHITECTURE.md ("JSON of the commands").
//
// Bad input found while computing (an InvalidParameter of a model, a Rayleigh fit with
// negative damping, a controller that cannot be designed) is thrown as study::StudyFileError
// located in the study file; numerics::NumericalFailure passes through.

#include <memory>
#include <vector>
#include <nlohmann/json.hpp>

#include "engine/control/gain_schedule.h"
#include "engine/evaluation/evaluate.h"
#include "engine/evaluation/robust_margins.h"
#include "engine/evaluation/sample_evaluation.h"
#include "engine/model/model_summary.h"
#include "engine/simulate/stability.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

// ---- buckle model ----
struct ModelReport {
  model::ModelSummary summary;
  double F_cr_reduced_N = NAN;  // critical load of the controller's reduced model; NaN: passive study
};
ModelReport model_report(const StudyDefinition& study);
// nodes, dofs, F_cr_N, buckling_loads_N, natural_frequencies_Hz, F_cr_reduced_N (null for a
// passive study), damping {...}, F_adm_static_N, admissible_deflection_m.
nlohmann::json model_json(const ModelReport& report);

// ---- buckle design ----
// The gain schedule of the study's design model; "controller.kind = none" and a failed design
// are StudyFileErrors.
std::shared_ptr<control::GainSchedule> design_schedule(const StudyDefinition& study, const EvaluationInput& in);
// kind, F_cr_N, F_cr_reduced_N, modal_filter_condition, state_order, input_order, schedule[]
// (load_N, basis_load_N, F_cr_reduced_N, care_relative_residual, care_condition_estimate,
// modal_filter_condition, K [4 x 12] as rows, closed_loop_poles [{re, im}] sorted by real then
// imaginary part; with `matrices` also A, B, Q, R of the CARE).
nlohmann::json design_json(const EvaluationInput& in, const control::GainSchedule& schedule, bool matrices);
// Closed-loop poles of a design point sorted by real, then imaginary part (design_json's order).
std::vector<std::complex<double>> sorted_poles(const control::SchedulePoint& point);

// ---- buckle stability ----
struct StabilityRequest {
  double scan_step_N = 500.0;
  double tolerance_N = 0.5;
  int threads = 1;  // spectra of the scan computed at once (the result does not depend on it)
  bool continuous = false;
  // The loop's margins (simulate/loop_margins.h) at F_max_eigen and at 0.9 F_max_eigen
  // (discrete analysis only), and with [evaluate.margins] F_max_robust and the robust ceiling.
  bool margins = false;
};
struct StabilityReport {
  double F_cr_N = NAN;
  bool continuous = false;
  simulate::StabilityBoundary boundary;
  std::vector<simulate::LoadMargins> margins;  // at F_max_eigen, 0.9 F_max_eigen
  MarginParameters required;                   // the study's [evaluate.margins]
  RobustMargins robust;                        // where required.enabled()
  double sample_rate_Hz = NAN;
  double delay_samples = 0;                    // controller.computation_delay_samples
};
StabilityReport stability_report(const StudyDefinition& study, const StabilityRequest& request);
// F_cr_N, F_max_eigen_N, F_max_eigen_over_F_cr, status, time_domain, unstable_mode {load_N,
// plane, frequency_Hz, growth_rate_per_s, structural_mode, structural_fraction, kind} or null,
// evaluations, wall_time_s; with margins: `margins` [{load_N, fraction_of_F_max_eigen, planes
// [{plane, spectral_radius, loops [{channel, rhp_poles_per_s, rhp_zeros_per_s [{re, im}],
// sensitivity_floor}], sensitivity_floor, sensitivity_peak, sensitivity_peak_frequency_Hz,
// gain_margin [lo, hi], extra_delay_samples, closest_higher_mode {mode, frequency_Hz, modulus,
// distance_to_unit_circle}}]}], and always F_max_robust_N, robust_ceiling_N (null unless
// [evaluate.margins] sets them) and `robust` (null, or {required {sensitivity_peak,
// zeta_higher, gain}, F_max_robust_N, status, failed, robust_ceiling_N, ceiling_status}).
// README, "Margins", lists them with units.
nlohmann::json stability_json(const StabilityReport& report);

// ---- buckle simulate ----
// The study reduced to its nominal sample and the ramps (no sweep, evaluate.mode = ramp, the
// passive ramp on; evaluate.traces = 1 if traces are kept), as `buckle simulate` runs it.
StudyDefinition simulation_study(const StudyDefinition& study, bool keep_traces);
// Evaluates simulation_study's nominal sample; a failed sample rethrows its own exception.
SampleOutcome simulate_nominal(const StudyDefinition& simulation, bool keep_traces);
// Every per-sample output (io/sample_outputs.h, null where not evaluated), passive_status,
// status (the ramp outcome) and steps.
nlohmann::json simulate_json(const SampleOutcome& outcome);

}  // namespace buckle::study
