#include "engine/evaluation/command_reports.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/control/controller_kinds.h"
#include "engine/control/design_failure.h"
#include "engine/control/integral_lqr.h"
#include "engine/control/modal_model.h"
#include "engine/io/json_number.h"
#include "engine/io/sample_outputs.h"
#include "engine/model/invalid_parameter.h"
#include "engine/model/structural_model.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_file_error.h"

namespace buckle::study {
namespace {

using io::number_or_null;

// F_cr of the controller's reduced model (control/modal_model.h) for the study's modal basis,
// at the basis of the highest design load (where it matters: the gains beyond F_cr).
double reduced_critical_load(const StudyDefinition& study) {
  const model::StructuralModel design = model::build_structural_model(study.model);
  const double F_top = study.controller.schedule.design_loads_N.back();
  const double F_b = control::basis_load_for(study.controller.modal_basis, F_top, design.F_cr_N);
  return control::reduce(design, control::compute_modal_basis(design, F_b)).F_cr_reduced_N;
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(number_or_null(m(i, j)));
    rows.push_back(row);
  }
  return rows;
}

// The CARE data of one design point, exactly as design_lqr() (integral_lqr.cc) forms them.
void add_matrices(nlohmann::json& point, const control::SchedulePoint& p, const control::ControllerParameters& c) {
  const control::AugmentedSystem s = control::augment(p.reduced, p.load_N);
  const control::Matrix12 Q = control::state_weight_matrix(c.q);
  const int n = static_cast<int>(p.design.care.K.cols());  // 8 (lqr) or 12 (integral_lqr)
  point["A"] = matrix_json(s.A.topLeftCorner(n, n));
  point["B"] = matrix_json(s.B.topRows(n));
  point["Q"] = matrix_json(Q.topLeftCorner(n, n));
  point["R"] = matrix_json(control::input_weight_matrix(c.r));
}

nlohmann::json complex_list(const std::vector<std::complex<double>>& v, double below) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& z : v)
    if (std::abs(z) < below) a.push_back({{"re", z.real()}, {"im", z.imag()}});
  return a;
}

// One load's margins (stability_json): RHP zeros listed up to the sample rate's 2 pi f_s
// (the floor takes all of them).
nlohmann::json load_margins_json(const simulate::LoadMargins& m, const StabilityReport& report) {
  const double listed = 2 * std::numbers::pi * report.sample_rate_Hz;
  nlohmann::json planes = nlohmann::json::array();
  for (const simulate::PlaneMargins& p : m.planes) {
    nlohmann::json loops = nlohmann::json::array();
    const double tau = simulate::loop_delay_s(report.delay_samples, 1.0 / report.sample_rate_Hz);
    for (const simulate::ChannelPolesZeros& c : p.channels)
      loops.push_back({{"channel", simulate::to_string(c.channel)},
                       {"rhp_poles_per_s", complex_list(c.rhp_poles, INFINITY)},
                       {"rhp_zeros_per_s", complex_list(c.rhp_zeros, listed)},
                       {"sensitivity_floor", simulate::sensitivity_floor(c, tau)}});
    nlohmann::json higher = nullptr;
    if (p.higher.mode > 0)
      higher = {{"mode", p.higher.mode},
                {"frequency_Hz", p.higher.frequency_Hz},
                {"modulus", p.higher.modulus},
                {"distance_to_unit_circle", p.higher.distance}};
    planes.push_back({{"plane", p.plane == 0 ? "y" : "z"},
                      {"spectral_radius", number_or_null(p.spectral_radius)},
                      {"loops", loops},
                      {"sensitivity_floor", p.sensitivity_floor},
                      {"sensitivity_peak", number_or_null(p.peak.peak)},
                      {"sensitivity_peak_frequency_Hz", number_or_null(p.peak.frequency_Hz)},
                      {"gain_margin", {number_or_null(p.gain.lo), number_or_null(p.gain.hi)}},
                      {"extra_delay_samples", number_or_null(p.extra_delay_samples)},
                      {"closest_higher_mode", higher}});
  }
  return {{"load_N", m.load_N},
          {"fraction_of_F_max_eigen", report.boundary.F_max_eigen_N > 0 ? m.load_N / report.boundary.F_max_eigen_N : 1.0},
          {"planes", planes}};
}

// What integral_lqg designed at one point, per plane (control/integral_lqg.h); with `matrices`
// also the discrete design model, the weights and both DARE solutions.
nlohmann::json lqg_json(const control::LqgReport& report, bool matrices) {
  nlohmann::json planes = nlohmann::json::array();
  for (int p = 0; p < 2; ++p) {
    const control::LqgPlaneReport& r = report.planes[p];
    nlohmann::json poles = nlohmann::json::array();
    for (int i = 0; i < r.loop_poles.size(); ++i) poles.push_back({{"re", r.loop_poles(i).real()}, {"im", r.loop_poles(i).imag()}});
    nlohmann::json j = {{"plane", p == 0 ? "y" : "z"},
                        {"modes", r.modes},
                        {"model_states", r.model_states},
                        {"lqr_dare_relative_residual", number_or_null(r.lqr.relative_residual)},
                        {"lqr_spectral_radius", number_or_null(r.lqr.spectral_radius)},
                        {"kalman_dare_relative_residual", number_or_null(r.kalman.relative_residual)},
                        {"kalman_spectral_radius", number_or_null(r.kalman.spectral_radius)},
                        {"design_loop_spectral_radius", number_or_null(r.loop_spectral_radius)},
                        {"static_correction", matrix_json(r.static_correction)},
                        {"integral_row", matrix_json(r.integral_row)},
                        {"K", matrix_json(r.K)},
                        {"L", matrix_json(r.L)},
                        {"design_loop_poles_z", poles}};
    if (matrices) {
      j["Phi"] = matrix_json(r.Phi);
      j["Gamma"] = matrix_json(r.Gamma);
      j["Gamma_w"] = matrix_json(r.Gamma_w);
      j["H"] = matrix_json(r.H);
      j["Phi_aug"] = matrix_json(r.Phi_aug);
      j["Gamma_aug"] = matrix_json(r.Gamma_aug);
      j["Q"] = matrix_json(r.Q);
      j["R"] = matrix_json(r.R);
      j["W"] = matrix_json(r.W);
      j["V"] = matrix_json(r.V);
      j["X_lqr"] = matrix_json(r.lqr.X);
      j["X_kalman"] = matrix_json(r.kalman.X);
    }
    planes.push_back(std::move(j));
  }
  return planes;
}

}  // namespace

ModelReport model_report(const StudyDefinition& study) {
  // A refusal found only while analysing the model (e.g. a Rayleigh fit with negative modal
  // damping, model.damping.model) is still bad input: reported where the file sets the key.
  return with_study_positions(study, [&] {
    ModelReport r;
    r.summary = model::summarize_model(model::assemble_fe_model(study.model), study.imperfection);
    if (control::has_controller(study.controller)) r.F_cr_reduced_N = reduced_critical_load(study);
    return r;
  });
}

nlohmann::json model_json(const ModelReport& report) {
  const model::ModelSummary& s = report.summary;
  nlohmann::json freqs = nlohmann::json::array(), ratios = nlohmann::json::array();
  for (const auto& m : s.modes) {
    freqs.push_back(m.frequency_Hz);
    ratios.push_back(m.damping_ratio);
  }
  const double zero = s.rayleigh.zero_crossing_rad_per_s;
  nlohmann::json j;
  j["nodes"] = s.nodes;
  j["dofs"] = s.dofs;
  j["F_cr_N"] = s.F_cr_N;
  j["buckling_loads_N"] = s.buckling_loads_N;
  j["natural_frequencies_Hz"] = freqs;
  j["F_cr_reduced_N"] = number_or_null(report.F_cr_reduced_N);
  j["damping"] = {
      {"model", s.damping_model == model::DampingModel::modal ? "modal" : "rayleigh"},
      {"rayleigh_alpha_per_s", s.rayleigh.fit.alpha_per_s},
      {"rayleigh_beta_s", s.rayleigh.fit.beta_s},
      {"modal_damping_ratios", ratios},
      {"rayleigh_negative_modes", s.rayleigh.negative_modes},
      {"rayleigh_zero_crossing_Hz", number_or_null(zero > 0 ? zero / (2 * std::numbers::pi) : NAN)},
  };
  j["F_adm_static_N"] = s.F_adm_static_N;
  j["admissible_deflection_m"] = s.admissible_deflection_m;
  return j;
}

std::shared_ptr<control::GainSchedule> design_schedule(const StudyDefinition& s, const EvaluationInput& in) {
  try {
    if (!control::has_controller(in.controller))
      throw InvalidParameter("controller.kind", "\"none\"", "there is no controller to design");
    return build_schedule(in);
  } catch (const InvalidParameter& e) {
    throw StudyFileError(s.file, s.position_of_path(e.field()), e.field(), e.value(), e.reason());
  } catch (const control::DesignFailure& e) {
    throw StudyFileError(s.file, {}, "", "", std::string("controller design failed: ") + e.what());
  }
}

std::vector<std::complex<double>> sorted_poles(const control::SchedulePoint& point) {
  const Eigen::VectorXcd& poles = point.design.care.closed_loop_poles;
  std::vector<std::complex<double>> v(poles.data(), poles.data() + poles.size());
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return v;
}

nlohmann::json design_json(const EvaluationInput& in, const control::GainSchedule& schedule, bool matrices) {
  nlohmann::json points = nlohmann::json::array();
  for (const control::SchedulePoint& p : schedule.points()) {
    nlohmann::json poles = nlohmann::json::array();
    for (const auto& z : sorted_poles(p)) poles.push_back({{"re", z.real()}, {"im", z.imag()}});
    nlohmann::json point = {{"load_N", p.load_N},
                            {"basis_load_N", p.reduced.basis_load_N},
                            {"F_cr_reduced_N", number_or_null(p.reduced.F_cr_reduced_N)},
                            {"care_relative_residual", number_or_null(p.design.care.relative_residual)},
                            {"care_condition_estimate", number_or_null(p.design.care.condition_estimate)},
                            {"modal_filter_condition", number_or_null(p.modal_filter_condition)},
                            {"K", matrix_json(p.design.K)},
                            {"closed_loop_poles", poles}};
    if (p.lqg) {
      // No CARE, no 4 x 12 gain, no modal filter: the LQG report per plane instead.
      for (const char* key : {"care_relative_residual", "care_condition_estimate", "modal_filter_condition", "K"})
        point[key] = nullptr;
      point["closed_loop_poles"] = nlohmann::json::array();
      point["lqg"] = lqg_json(*p.lqg, matrices);
    } else if (matrices) {
      add_matrices(point, p, in.controller);
    }
    points.push_back(std::move(point));
  }
  const control::SchedulePoint& first = schedule.points().front();
  nlohmann::json j;
  j["kind"] = control::kind_name(in.controller.kind);
  j["F_cr_N"] = schedule.plant().F_cr_N;
  j["F_cr_reduced_N"] = number_or_null(first.reduced.F_cr_reduced_N);
  j["modal_filter_condition"] = number_or_null(first.modal_filter_condition);
  j["state_order"] = {"q1_y",     "q1_z",     "q2_y",          "q2_z",          "q1_dot_y",      "q1_dot_z",
                      "q2_dot_y", "q2_dot_z", "integral_q1_y", "integral_q1_z", "integral_q2_y", "integral_q2_z"};
  j["input_order"] = {"F_y_A", "F_z_A", "F_y_B", "F_z_B"};
  j["schedule"] = points;
  return j;
}

StabilityReport stability_report(const StudyDefinition& s, const StabilityRequest& request) {
  return with_study_positions(s, [&] {
    const EvaluationInput in = evaluation_input(s);
    if (request.continuous && in.controller.computation_delay_samples > 0)
      throw InvalidParameter("controller.computation_delay_samples", format_value(in.controller.computation_delay_samples),
                             "the continuous-time analysis (--continuous) has no computation delay: analyse the "
                             "sampled loop, or set the delay to 0");
    const simulate::TruthPlant truth = build_truth(in, TruthUse::frozen_load);
    std::shared_ptr<control::GainSchedule> schedule;
    if (control::has_controller(in.controller)) schedule = build_schedule(in);
    simulate::BoundaryOptions bo;
    bo.F_start_N = in.load.start_N;
    bo.F_end_N = in.load.end_N;
    bo.scan_step_N = request.scan_step_N;
    bo.tolerance_N = request.tolerance_N;
    bo.threads = request.threads;
    bo.domain = request.continuous ? simulate::TimeDomain::continuous : simulate::TimeDomain::discrete;
    StabilityReport r;
    r.boundary = simulate::stability_boundary(truth, schedule.get(), in.controller, bo);
    r.F_cr_N = truth.model->F_cr_N;
    r.continuous = request.continuous;
    r.required = s.evaluate.margins;
    r.sample_rate_Hz = in.controller.sample_rate_Hz;
    r.delay_samples = in.controller.computation_delay_samples;
    if (request.margins && !request.continuous) {
      if (schedule)
        for (double share : {1.0, 0.9})
          r.margins.push_back(simulate::load_margins(truth, *schedule, share * r.boundary.F_max_eigen_N));
      if (s.evaluate.margins.enabled()) {
        EvaluateParameters ev = s.evaluate;
        ev.eigen_scan_step_N = request.scan_step_N;
        ev.eigen_tolerance_N = request.tolerance_N;
        r.robust = robust_margins(in, truth, schedule.get(), ev);
      }
    }
    return r;
  });
}

nlohmann::json stability_json(const StabilityReport& report) {
  const simulate::StabilityBoundary& b = report.boundary;
  nlohmann::json j;
  j["F_cr_N"] = report.F_cr_N;
  j["F_max_eigen_N"] = b.F_max_eigen_N;
  j["F_max_eigen_over_F_cr"] = b.F_max_eigen_N / report.F_cr_N;
  j["status"] = simulate::to_string(b.status);
  j["time_domain"] = report.continuous ? "continuous" : "discrete";
  if (b.status != simulate::BoundaryStatus::stable_to_end)
    j["unstable_mode"] = {{"load_N", b.mode.load_N},
                          {"plane", b.mode.plane == 0 ? "y" : "z"},
                          {"frequency_Hz", b.mode.frequency_Hz},
                          {"growth_rate_per_s", b.mode.growth_rate_per_s},
                          {"structural_mode", b.mode.structural_mode},
                          {"structural_fraction", b.mode.structural_fraction},
                          {"kind", b.mode.kind()}};
  else
    j["unstable_mode"] = nullptr;
  j["evaluations"] = b.evaluations;
  j["wall_time_s"] = b.wall_time_s;
  if (!report.margins.empty()) {
    nlohmann::json loads = nlohmann::json::array();
    for (const simulate::LoadMargins& m : report.margins) loads.push_back(load_margins_json(m, report));
    j["margins"] = loads;
  }
  const RobustMargins& rm = report.robust;
  j["F_max_robust_N"] = rm.boundary ? number_or_null(rm.boundary->F_max_robust_N) : nlohmann::json(nullptr);
  j["robust_ceiling_N"] = rm.ceiling ? number_or_null(rm.ceiling->F_N) : nlohmann::json(nullptr);
  if (rm.boundary || rm.ceiling) {
    const MarginParameters& q = report.required;
    nlohmann::json r;
    r["required"] = {{"sensitivity_peak", q.sensitivity_peak > 0 ? nlohmann::json(q.sensitivity_peak) : nlohmann::json(nullptr)},
                     {"zeta_higher", q.zeta_higher},
                     {"gain", q.gain}};
    r["F_max_robust_N"] = j["F_max_robust_N"];
    r["status"] = rm.boundary ? nlohmann::json(simulate::to_string(rm.boundary->status)) : nlohmann::json(nullptr);
    r["failed"] = rm.boundary ? nlohmann::json(rm.boundary->failed) : nlohmann::json(nullptr);
    r["robust_ceiling_N"] = j["robust_ceiling_N"];
    r["ceiling_status"] = rm.ceiling ? nlohmann::json(simulate::to_string(rm.ceiling->status)) : nlohmann::json(nullptr);
    j["robust"] = r;
  } else {
    j["robust"] = nullptr;
  }
  return j;
}

StudyDefinition simulation_study(const StudyDefinition& study, bool keep_traces) {
  StudyDefinition s = study;
  s.sweep = SweepDefinition{};
  s.evaluate.mode = EvaluateMode::ramp;
  s.evaluate.passive = true;
  s.evaluate.traces = keep_traces ? 1 : 0;
  return s;
}

SampleOutcome simulate_nominal(const StudyDefinition& s, bool keep_traces) {
  return with_study_positions(s, [&] {
    const SamplePlan plan = build_plan(s.sweep, static_cast<uint64_t>(s.study.seed));
    SampleOutcome r = evaluate_sample(s, plan, 0, keep_traces);
    if (!r.ok) {  // the sample's own error: bad input, a failed design or solver, or a defect
      if (r.failure) std::rethrow_exception(r.failure);
      throw std::runtime_error(r.message);
    }
    return r;
  });
}

nlohmann::json simulate_json(const SampleOutcome& r) {
  nlohmann::json j = io::sample_outputs_json(r);  // every per-sample output, as in the results file
  j["passive_status"] = r.passive_outcome;
  j["status"] = r.ramp_outcome;
  j["steps"] = r.ramp_steps;
  return j;
}

}  // namespace buckle::study
