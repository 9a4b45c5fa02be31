#include "engine/evaluation/sample_evaluation.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <vector>

#include "engine/control/controller_kinds.h"
#include "engine/evaluation/robust_margins.h"
#include "engine/model/invalid_parameter.h"
#include "engine/numerics/random_stream.h"
#include "engine/simulate/stability.h"
#include "engine/study/parameter_paths.h"

namespace buckle::study {
namespace {

// Serialises every field of a parameter struct as "path=value;" through its field list.
class KeyWriter {
 public:
  explicit KeyWriter(std::string& out, std::string prefix = "") : out_(out), prefix_(std::move(prefix)) {}
  void number(std::string_view k, double& v, std::string_view, std::string_view) { put(k, v); }
  void integer(std::string_view k, int& v, std::string_view, std::string_view) { put(k, v); }
  void flag(std::string_view k, bool& v, std::string_view) { put(k, v ? 1.0 : 0.0); }
  void text(std::string_view k, std::string& v, std::string_view) { out_ += prefix_ + std::string(k) + "=" + v + ";"; }
  void number_list(std::string_view k, std::vector<double>& v, std::string_view, std::string_view) {
    for (size_t i = 0; i < v.size(); ++i) put(std::string(k) + "[" + std::to_string(i) + "]", v[i]);
  }
  template <class E>
  void choice(std::string_view k, E& v, ChoiceList<E>, std::string_view) { put(k, static_cast<double>(v)); }
  template <class Fn>
  void table(std::string_view k, Fn&& fn) {
    KeyWriter sub(out_, prefix_ + std::string(k) + ".");
    fn(sub);
  }

 private:
  void put(std::string_view k, double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out_ += prefix_ + std::string(k) + "=" + buffer + ";";
  }
  std::string& out_;
  std::string prefix_;
};

template <class T>
void append_key(std::string& out, const char* name, T value) {  // by value: visit() needs mutable
  KeyWriter w(out);
  w.table(name, [&](auto& sub) { value.visit(sub); });
}

void apply(StudyDefinition& target, const std::string& path, double value) {
  auto fields = numeric_fields(target);
  fields.at(path).set(value);
}

Trace make_trace(const char* kind) {
  Trace t;
  t.kind = kind;
  return t;
}

simulate::TraceSink recorder(Trace& t) {
  return [&t](const simulate::TraceSample& s) {
    t.t_s.push_back(s.t_s);
    t.F_x_N.push_back(s.F_N);
    t.v_c_m.push_back(s.v_c_m);
    t.w_c_m.push_back(s.w_c_m);
    t.u_N.push_back({s.u_N(0), s.u_N(1), s.u_N(2), s.u_N(3)});
    t.strain.push_back({s.strain(0), s.strain(1), s.strain(2), s.strain(3)});
  };
}

}  // namespace

std::string truth_key(const EvaluationInput& in, TruthUse use) {
  std::string k;
  append_key(k, "truth", in.truth);
  char b[300];
  const simulate::LoopHardware h = simulate::loop_hardware(in.controller, in.simulation);
  std::snprintf(b, sizeof b, "fs=%.17g;lift=%d;fa=%.17g;aa=%d,%.17g;delay=%.17g;strokes=%d;lo=%.17g;hi=%.17g;tol=%.17g;int=%d;",
                in.controller.sample_rate_Hz, truth_lift(in, use), h.actuator_bandwidth_Hz, h.filter_order,
                h.filter_order > 0 ? h.filter_cutoff_Hz : 0.0, h.delay_samples, h.strokes ? 1 : 0,
                in.load.start_N, in.load.end_N, in.simulation.family_tolerance,
                static_cast<int>(in.simulation.integrator));
  return k + b;
}

std::string design_key(const EvaluationInput& in) {
  std::string k;
  append_key(k, "design", in.design);
  append_key(k, "controller", in.controller);
  return k;
}

template <class T, class Build>
std::shared_ptr<const T> PlantCache::get(Entries<T>& entries, const std::string& key, Build&& build) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries.begin(); it != entries.end(); ++it)
      if (it->first == key) {
        entries.splice(entries.begin(), entries, it);  // most recently used first
        return entries.front().second;
      }
  }
  // Built outside the lock (it takes milliseconds); two threads may build the same entry, which
  // is harmless: the build is deterministic.
  std::shared_ptr<const T> value = build();
  std::lock_guard<std::mutex> lock(mutex_);
  entries.emplace_front(key, value);
  while (entries.size() > capacity_) entries.pop_back();
  return value;
}

std::shared_ptr<const simulate::TruthPlant> PlantCache::truth(const EvaluationInput& in, TruthUse use) {
  return get(truths_, truth_key(in, use),
             [&] { return std::make_shared<const simulate::TruthPlant>(build_truth(in, use)); });
}

std::shared_ptr<const control::GainSchedule> PlantCache::schedule(const EvaluationInput& in) {
  return get(schedules_, design_key(in), [&] { return std::shared_ptr<const control::GainSchedule>(build_schedule(in)); });
}

EvaluationInput sample_input(const StudyDefinition& nominal, const SamplePlan& plan, long long i) {
  return sample_input(nominal, plan.row(i));
}

EvaluationInput sample_input(const StudyDefinition& nominal, const std::vector<double>& values) {
  const std::vector<SweepParameter> columns = nominal.sweep.columns();  // nested: outer, then inner
  if (values.size() > columns.size())
    throw std::invalid_argument("sample_input: " + std::to_string(values.size()) + " values for " +
                                std::to_string(columns.size()) + " sweep parameters");
  StudyDefinition truth = nominal, design = nominal;
  for (size_t j = 0; j < values.size(); ++j) {
    const SweepParameter& p = columns[j];
    const double v = values[j];
    std::vector<std::string> paths = p.tied;
    paths.insert(paths.begin(), p.path);
    for (const std::string& path : paths) {
      const bool model_key = path.rfind("model.", 0) == 0;
      if (!model_key || p.applies_to != AppliesTo::design) apply(truth, path, v);
      if (!model_key || p.applies_to != AppliesTo::truth) apply(design, path, v);
    }
  }
  EvaluationInput in;
  in.truth = truth.model;
  in.design = design.model;
  in.imperfection = truth.imperfection;
  in.load = truth.load;
  in.controller = design.controller;
  in.simulation = truth.simulation;
  in.truth.validate();
  in.design.validate();
  in.imperfection.validate();
  in.load.validate();
  in.controller.validate();
  in.simulation.validate();
  return in;
}

SampleOutcome evaluate_sample(const StudyDefinition& nominal, const SamplePlan& plan, long long i,
                              bool keep_traces, PlantCache* cache) {
  SampleOutcome out = evaluate_values(nominal, plan.row(i), keep_traces, cache, plan.seed(i));
  out.index = i;
  out.seed = plan.seed(i);
  return out;
}

uint64_t noise_stream_key(uint64_t sample_key) { return RandomStream(sample_key, kGaugeNoiseStream).key(); }

SampleOutcome evaluate_values(const StudyDefinition& nominal, const std::vector<double>& values,
                              bool keep_traces, PlantCache* cache, uint64_t sample_key) {
  const auto t0 = std::chrono::steady_clock::now();
  SampleOutcome out;
  out.parameters = values;
  try {
    const EvaluationInput in = sample_input(nominal, values);
    const EvaluateParameters& ev = nominal.evaluate;
    const bool ramp = ev.mode != EvaluateMode::eigen;
    const bool eigen = ev.mode != EvaluateMode::ramp;
    const TruthUse use = ramp ? TruthUse::ramp : TruthUse::frozen_load;
    std::shared_ptr<const simulate::TruthPlant> truth =
        cache ? cache->truth(in, use) : std::make_shared<const simulate::TruthPlant>(build_truth(in, use));
    out.F_cr_N = truth->model->F_cr_N;
    std::shared_ptr<const control::GainSchedule> schedule;
    if (control::has_controller(in.controller)) {
      schedule = cache ? cache->schedule(in) : build_schedule(in);
      out.F_cr_reduced_N = schedule->points().back().reduced.F_cr_reduced_N;
    }
    simulate::RampSetup setup = ramp_setup(in);
    setup.noise_key = noise_stream_key(sample_key);
    // Passive and controlled ramps in one pass over the load (closed_loop.h: the segment maps
    // are interpolated once for both; each result is what it would be alone).
    const bool passive = ramp && (ev.passive || !schedule);
    const bool controlled = ramp && schedule;
    Trace passive_trace = make_trace("passive"), controlled_trace = make_trace("controlled");
    std::optional<control::SampledController> controller;
    std::vector<simulate::RampVariant> variants;
    if (passive) variants.push_back({nullptr, keep_traces ? recorder(passive_trace) : simulate::TraceSink{}});
    if (controlled) {
      // The schedule's recompute cache is per sample.
      controller.emplace(in.controller, std::make_shared<control::GainSchedule>(*schedule));
      variants.push_back({&*controller, keep_traces ? recorder(controlled_trace) : simulate::TraceSink{}});
    }
    // No variants (eigen only): no ramp, an empty result list.
    const std::vector<simulate::RampResult> results = simulate::simulate_ramps(*truth, variants, setup);
    if (passive) {
      const simulate::RampResult& r = results.front();
      out.F_adm_passive_N = r.F_max_N;
      out.passive_outcome = simulate::to_string(r.status);
      if (!schedule) {
        out.F_max_N = r.F_max_N;
        out.ramp_outcome = simulate::to_string(r.status);
        out.ramp_steps = r.steps;
        out.peak_stack_force_N = r.peak_stack_force_N;
        out.peak_stroke_m = r.peak_stroke_m;
      }
      if (keep_traces) out.traces.push_back(std::move(passive_trace));
    }
    if (controlled) {
      const simulate::RampResult& r = results.back();
      out.F_max_N = r.F_max_N;
      out.ramp_outcome = simulate::to_string(r.status);
      out.ramp_steps = r.steps;
      out.peak_stack_force_N = r.peak_stack_force_N;
      out.peak_stroke_m = r.peak_stroke_m;
      if (keep_traces) out.traces.push_back(std::move(controlled_trace));
    }
    if (eigen) {
      std::optional<control::GainSchedule> own;
      if (schedule) own.emplace(*schedule);
      simulate::BoundaryOptions bo;
      bo.F_start_N = in.load.start_N;
      bo.F_end_N = in.load.end_N;
      bo.scan_step_N = ev.eigen_scan_step_N;
      bo.tolerance_N = ev.eigen_tolerance_N;
      const simulate::StabilityBoundary b =
          simulate::stability_boundary(*truth, own ? &*own : nullptr, in.controller, bo);
      out.F_max_eigen_N = b.F_max_eigen_N;
      out.eigen_outcome = simulate::to_string(b.status);
      if (b.status != simulate::BoundaryStatus::stable_to_end) {
        out.unstable_frequency_Hz = b.mode.frequency_Hz;
        out.unstable_growth_rate_per_s = b.mode.growth_rate_per_s;
        out.unstable_mode = b.mode.structural_mode;
      }
    }
    if (ev.margins.enabled()) {
      std::optional<control::GainSchedule> own;
      if (schedule) own.emplace(*schedule);
      const RobustMargins r = robust_margins(in, *truth, own ? &*own : nullptr, ev);
      if (r.boundary) out.F_max_robust_N = r.boundary->F_max_robust_N;
      if (r.ceiling) out.robust_ceiling_N = r.ceiling->F_N;
    }
  } catch (const InvalidParameter& e) {
    out.ok = false;
    out.message = std::string("invalid parameters: ") + e.what();
    out.failure = std::current_exception();
  } catch (const std::exception& e) {
    out.ok = false;
    out.message = e.what();
    out.failure = std::current_exception();
  }
  out.F_max_over_F_cr = out.F_max_N / out.F_cr_N;
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace buckle::study
