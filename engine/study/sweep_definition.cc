#include "engine/study/sweep_definition.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/model/invalid_parameter.h"

namespace buckle::study {
namespace {

// a b for a, b >= 0, saturated at kMaxSamples + 1 (sample_count's "above the limit").
long long saturated_product(long long a, long long b) {
  if (a != 0 && b > (SweepDefinition::kMaxSamples + 1) / a) return SweepDefinition::kMaxSamples + 1;
  return std::min(a * b, SweepDefinition::kMaxSamples + 1);
}

}  // namespace

long long SweepDefinition::sample_count() const {
  switch (method) {
    case SweepMethod::single: return 1;
    case SweepMethod::grid: {
      // Saturated one above the limit: four axes of 65536 values would overflow 64 bits.
      long long n = 1;
      for (const auto& p : parameters) {
        const auto count = static_cast<long long>(p.values.size());
        if (count != 0 && n > kMaxSamples / count) return kMaxSamples + 1;
        n *= count;
      }
      return n;
    }
    case SweepMethod::monte_carlo:
    case SweepMethod::latin_hypercube:
    case SweepMethod::sobol_sequence: return samples;
    case SweepMethod::sobol: return saturated_product(samples, static_cast<long long>(parameters.size()) + 2);
    case SweepMethod::morris: return saturated_product(samples, static_cast<long long>(parameters.size()) + 1);
    case SweepMethod::nested: {
      long long n = samples;
      for (const auto& p : outer) n = saturated_product(n, static_cast<long long>(p.values.size()));
      return n;
    }
  }
  return 0;
}

std::vector<SweepParameter> SweepDefinition::columns() const {
  std::vector<SweepParameter> c = outer;
  c.insert(c.end(), parameters.begin(), parameters.end());
  return c;
}

const char* to_string(SweepMethod m) {
  switch (m) {
    case SweepMethod::single: return "single";
    case SweepMethod::grid: return "grid";
    case SweepMethod::monte_carlo: return "monte_carlo";
    case SweepMethod::latin_hypercube: return "latin_hypercube";
    case SweepMethod::sobol_sequence: return "sobol_sequence";
    case SweepMethod::sobol: return "sobol";
    case SweepMethod::morris: return "morris";
    case SweepMethod::nested: return "nested";
  }
  return "?";
}

std::string applies_to_column(const SweepParameter& p) {
  return p.path.rfind("model.", 0) == 0 ? to_string(p.applies_to) : "";
}

const char* to_string(AppliesTo a) {
  switch (a) {
    case AppliesTo::truth: return "truth";
    case AppliesTo::design: return "design";
    case AppliesTo::both: return "both";
  }
  return "?";
}

void EvaluateParameters::validate() const {
  if (traces < 0 || traces > 1000)
    throw InvalidParameter("evaluate.traces", std::to_string(traces), "must be in 0..1000");
  if (!std::isfinite(eigen_scan_step_N) || eigen_scan_step_N <= 0)
    throw InvalidParameter("evaluate.eigen_scan_step_N", format_value(eigen_scan_step_N), "must be > 0");
  if (!std::isfinite(eigen_tolerance_N) || eigen_tolerance_N <= 0)
    throw InvalidParameter("evaluate.eigen_tolerance_N", format_value(eigen_tolerance_N), "must be > 0");
  margins.validate();
}

namespace {

std::string list_text(const std::vector<double>& v) {
  std::string t = "[";
  for (size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + format_value(v[i]);
  return t + "]";
}

}  // namespace

void MarginParameters::validate() const {
  if (!std::isfinite(sensitivity_peak) || sensitivity_peak < 0 || (sensitivity_peak > 0 && sensitivity_peak <= 1))
    throw InvalidParameter("evaluate.margins.sensitivity_peak", format_value(sensitivity_peak),
                           "must be > 1 (no loop has a peak below 1), or 0 for none");
  if (!zeta_higher.empty()) {
    const std::string key = "evaluate.margins.zeta_higher", text = list_text(zeta_higher);
    if (zeta_higher.size() != 2) throw InvalidParameter(key, text, "must be a range [lo, hi]");
    for (double z : zeta_higher)
      if (!std::isfinite(z) || z < 0 || z >= 1) throw InvalidParameter(key, text, "must lie in [0, 1)");
    if (zeta_higher[0] > zeta_higher[1]) throw InvalidParameter(key, text, "lo > hi");
  }
  if (!gain.empty()) {
    const std::string key = "evaluate.margins.gain", text = list_text(gain);
    if (gain.size() != 2) throw InvalidParameter(key, text, "must be a range [lo, hi]");
    if (gain[0] > gain[1]) throw InvalidParameter(key, text, "lo > hi");
    if (!(std::isfinite(gain[0]) && std::isfinite(gain[1]) && gain[0] > 0 && gain[0] <= 1 && gain[1] >= 1))
      throw InvalidParameter(key, text, "must hold the nominal gain: 0 < lo <= 1 <= hi, finite");
  }
}

}  // namespace buckle::study
