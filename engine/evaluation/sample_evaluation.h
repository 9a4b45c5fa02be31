#pragma once
// One sample of a study: apply the plan's values to the nominal study (truth and design sets,
// study/sweep_definition.h), evaluate it (ramp and/or stability boundary), and report the numbers or
// the reason it failed. Never throws for a sample's own problems (invalid drawn values, CARE
// failure, no static equilibrium at the start load): those become status "error" + message.

#include <exception>
#include <array>
#include <cmath>
#include <cstdint>
#include <list>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/sample_outputs.h"
#include "engine/evaluation/evaluate.h"
#include "engine/sampling/sampling.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

class PlantCache;

struct Trace {
  std::string kind;  // "controlled" | "passive"
  std::vector<double> t_s, F_x_N, v_c_m, w_c_m;
  std::vector<std::array<double, 4>> u_N, strain;
};

// The per-sample outputs (io/sample_outputs.h; F_max_N: the controlled ramp, the passive one if
// the controller is none) and what the evaluation reports beside them.
struct SampleOutcome : io::SampleOutputs {
  long long index = 0;
  uint64_t seed = 0;
  std::vector<double> parameters;
  bool ok = true;
  std::string message;
  std::exception_ptr failure;  // what made ok false (a one-sample command rethrows it); not stored
  long long ramp_steps = 0;      // samples of the main ramp (controlled, else passive)
  std::string passive_outcome;   // held | deflection_limit_reached | failed_nonfinite | "" (not run)
  std::vector<Trace> traces;     // filled when asked for (passive first)
};

// The evaluation input of sample i (truth/design split of model.* values, ties applied).
// Throws InvalidParameter for values the models refuse.
EvaluationInput sample_input(const StudyDefinition& nominal, const SamplePlan& plan, long long i);
// The same for given values of the sweep's parameters, in column order (SamplePlan::names):
// value j goes to parameter j; a plan without columns (the nominal sample of a study that has
// a sweep, as the optimizer evaluates it) gives none, and the study's values stay.
EvaluationInput sample_input(const StudyDefinition& nominal, const std::vector<double>& values);

SampleOutcome evaluate_sample(const StudyDefinition& nominal, const SamplePlan& plan, long long i,
                              bool keep_traces, PlantCache* cache = nullptr);
// One sample with given parameter values (index and seed of the outcome are left 0): exactly
// what evaluate_sample gives for a plan row holding the same values and stream key
// `sample_key` (SamplePlan::seed; it seeds the gauge noise, controller.sensor).
SampleOutcome evaluate_values(const StudyDefinition& nominal, const std::vector<double>& values,
                              bool keep_traces, PlantCache* cache = nullptr, uint64_t sample_key = 0);

// The gauge noise of a sample draws from RandomStream(sample_key, kGaugeNoiseStream)
// (numerics/random_stream.h), a stream of its own beside the sample's parameter draws.
inline constexpr uint64_t kGaugeNoiseStream = 1;
uint64_t noise_stream_key(uint64_t sample_key);

// Shares truth plants (exact-ZOH families) and gain schedules between samples whose truth
// model, respectively design model and controller, are identical (a grid over imperfection or
// weights re-uses one truth plant). Thread-safe; holds at most `capacity` entries of each kind.
class PlantCache {
 public:
  explicit PlantCache(size_t capacity = 4) : capacity_(capacity) {}
  std::shared_ptr<const simulate::TruthPlant> truth(const EvaluationInput& in, TruthUse use = TruthUse::ramp);
  // Throws control::DesignFailure like build_schedule().
  std::shared_ptr<const control::GainSchedule> schedule(const EvaluationInput& in);

 private:
  template <class T>
  using Entries = std::list<std::pair<std::string, std::shared_ptr<const T>>>;
  template <class T, class Build>
  std::shared_ptr<const T> get(Entries<T>& entries, const std::string& key, Build&& build);

  size_t capacity_;
  std::mutex mutex_;
  Entries<simulate::TruthPlant> truths_;
  Entries<control::GainSchedule> schedules_;
};

// Text key of every value a truth plant / a gain schedule depends on (for the cache and tests).
std::string truth_key(const EvaluationInput& in, TruthUse use = TruthUse::ramp);
std::string design_key(const EvaluationInput& in);

}  // namespace buckle::study
