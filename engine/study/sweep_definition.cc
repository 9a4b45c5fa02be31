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
}

}  // namespace buckle::study
