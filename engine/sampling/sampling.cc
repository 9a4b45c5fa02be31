#include "engine/sampling/sampling.h"

#include <boost/random/sobol.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <string>

#include "engine/sampling/gaussian_copula.h"
#include "engine/sampling/morris_design.h"
#include "engine/sampling/nested_design.h"
#include "engine/numerics/random_stream.h"
#include "engine/sampling/saltelli_design.h"

namespace buckle::study {

struct SobolSequence {
  boost::random::sobol engine;  // 64-bit points, at x_1 (Boost's first point)
};

static_assert(SweepDefinition::kMaxSobolDimensions == boost::random::default_sobol_table::max_dimension,
              "the parser's dimension limit is Boost's table size");

namespace {

// The engine at point sample + 1 of the sequence (see sampling.h).
boost::random::sobol sobol_at(const SobolSequence& sequence, long long sample) {
  boost::random::sobol e = sequence.engine;
  e.seed(static_cast<boost::uint_least64_t>(sample));
  return e;
}

// A 64-bit Sobol coordinate as u in (0, 1): exact for the first 2^53 points.
double sobol_unit(boost::uint_least64_t x) { return std::ldexp(static_cast<double>(x), -64); }

// Position of parameter j's value in grid point i (the last parameter varying fastest).
size_t grid_position(const std::vector<SweepParameter>& parameters, long long i, size_t j) {
  long long rest = i;
  for (size_t k = parameters.size(); k-- > j + 1;) rest /= static_cast<long long>(parameters[k].values.size());
  return static_cast<size_t>(rest % static_cast<long long>(parameters[j].values.size()));
}

// A sample's values from its independent uniforms u (one per parameter): through the copula
// (if any), then each parameter's inverse CDF (gaussian_copula.h).
std::vector<double> values_from_uniforms(const std::vector<SweepParameter>& parameters, const GaussianCopula* copula,
                                         std::vector<double> u) {
  if (copula) copula->apply(u);
  for (size_t j = 0; j < u.size(); ++j) u[j] = quantile(parameters[j].distribution, u[j]);
  return u;
}

// The values of a Monte Carlo sample whose stream key is `key`: u_j = draw j of the stream.
std::vector<double> monte_carlo_values(const std::vector<SweepParameter>& parameters, const GaussianCopula* copula,
                                       uint64_t key) {
  RandomStream s(key);
  std::vector<double> u(parameters.size());
  for (double& x : u) x = s.open_uniform();
  return values_from_uniforms(parameters, copula, std::move(u));
}

}  // namespace

io::DesignLayout SamplePlan::design_layout() const {
  io::DesignLayout d;
  d.seed = study_seed_;
  d.bootstrap = bootstrap_;
  if (copula_) {  // file columns: the outer ones (nested) come first
    for (size_t j : copula_->parameters) d.copula.columns.push_back(outer_.size() + j);
    d.copula.rank_correlation = copula_->rank_correlation;
    d.copula.normal_correlation = copula_->normal_correlation;
  }
  switch (method) {
    case SweepMethod::sobol:
      d.kind = io::DesignKind::saltelli;
      d.n_parameters = names.size();
      d.groups = samples / static_cast<long long>(names.size() + 2);
      break;
    case SweepMethod::morris:
      d.kind = io::DesignKind::morris;
      d.n_parameters = names.size();
      d.groups = samples / static_cast<long long>(names.size() + 1);
      d.morris_levels = morris_levels_;
      d.plan_samples = samples;
      if (morris_) d.morris_steps = [design = morris_](long long t) { return design->steps(t); };
      d.morris_bootstrap_key = RandomStream(study_seed_, kMorrisBootstrapStream).key();
      break;
    case SweepMethod::nested: {
      d.kind = io::DesignKind::nested;
      d.n_outer_parameters = outer_.size();
      d.n_parameters = names.size() - outer_.size();
      d.outer_points = outer_point_count(outer_);
      d.groups = samples / d.outer_points;
      for (long long o = 0; o < d.outer_points; ++o)
        for (size_t j = 0; j < outer_.size(); ++j) d.outer_values.push_back(outer_value(outer_, o, j));
      break;
    }
    default: break;
  }
  return d;
}

uint64_t SamplePlan::seed(long long sample) const {
  if (method == SweepMethod::nested)  // the inner sample's stream (nested_design.h)
    return RandomStream(study_seed_, static_cast<uint64_t>(nested_index(sample, outer_point_count(outer_)).inner)).key();
  return RandomStream(study_seed_, static_cast<uint64_t>(sample)).key();
}

std::vector<double> SamplePlan::monte_carlo_row(long long k) const {
  return monte_carlo_values(parameters_, copula_.get(), RandomStream(study_seed_, static_cast<uint64_t>(k)).key());
}

double SamplePlan::value(long long i, size_t j) const {
  if (i < 0 || i >= samples || j >= names.size())
    throw std::out_of_range("sample plan: no value for sample " + std::to_string(i) + ", parameter " +
                            std::to_string(j));
  switch (method) {
    case SweepMethod::single: return parameters_[j].nominal;
    case SweepMethod::grid: return parameters_[j].values[grid_position(parameters_, i, j)];
    case SweepMethod::monte_carlo: {
      if (copula_ && copula_->has_parameter(j)) return monte_carlo_row(i)[j];
      RandomStream s(seed(i));
      double u = 0;
      for (size_t k = 0; k <= j; ++k) u = s.open_uniform();  // draw j of the sample's stream
      return quantile(parameters_[j].distribution, u);
    }
    case SweepMethod::latin_hypercube: return stored_[static_cast<size_t>(i) * names.size() + j];
    case SweepMethod::sobol_sequence: {
      if (copula_ && copula_->has_parameter(j)) return row(i)[j];  // the copula needs the whole point
      boost::random::sobol e = sobol_at(*sobol_, i);
      e.discard(j);  // coordinate j of the point
      return quantile(parameters_[j].distribution, sobol_unit(e()));
    }
    case SweepMethod::sobol: return quantile(parameters_[j].distribution, saltelli_->unit(i, j));
    case SweepMethod::morris: return quantile(parameters_[j].distribution, morris_->unit_point(i)[j]);
    case SweepMethod::nested: {
      const NestedIndex at = nested_index(i, outer_point_count(outer_));
      if (j < outer_.size()) return outer_value(outer_, at.outer, j);
      return monte_carlo_row(at.inner)[j - outer_.size()];
    }
  }
  return 0.0;
}

std::vector<double> SamplePlan::row(long long i) const {
  std::vector<double> r(names.size());
  if (method == SweepMethod::monte_carlo && i >= 0 && i < samples) return monte_carlo_row(i);  // one pass
  if (method == SweepMethod::nested && i >= 0 && i < samples) {  // outer point, then the inner MC row
    const NestedIndex at = nested_index(i, outer_point_count(outer_));
    for (size_t j = 0; j < outer_.size(); ++j) r[j] = outer_value(outer_, at.outer, j);
    const std::vector<double> inner = monte_carlo_row(at.inner);
    std::copy(inner.begin(), inner.end(), r.begin() + static_cast<std::ptrdiff_t>(outer_.size()));
    return r;
  }
  if (method == SweepMethod::sobol_sequence && i >= 0 && i < samples) {  // one point
    boost::random::sobol e = sobol_at(*sobol_, i);
    for (size_t j = 0; j < r.size(); ++j) r[j] = sobol_unit(e());
    return values_from_uniforms(parameters_, copula_.get(), std::move(r));
  }
  if ((method == SweepMethod::sobol || method == SweepMethod::morris) && i >= 0 && i < samples) {
    // one Saltelli point, one trajectory point
    const std::vector<double> u = method == SweepMethod::sobol ? saltelli_->unit_row(i) : morris_->unit_point(i);
    for (size_t j = 0; j < r.size(); ++j) r[j] = quantile(parameters_[j].distribution, u[j]);
    return r;
  }
  for (size_t j = 0; j < r.size(); ++j) r[j] = value(i, j);
  return r;
}

long long plan_size(const SweepDefinition& sweep, long long limit) {
  long long n = sweep.sample_count();
  if (limit > 0) n = std::min(n, limit);
  if (limit > 0 && sweep.method != SweepMethod::grid && sweep.method != SweepMethod::single &&
      sweep.method != SweepMethod::sobol &&  // sobol, morris: the first N plan rows, like a grid
      sweep.method != SweepMethod::morris)
    n = limit;
  return n;
}

SamplePlan build_plan(const SweepDefinition& sweep, uint64_t seed, long long limit) {
  SamplePlan plan;
  plan.method = sweep.method;
  plan.study_seed_ = seed;
  plan.parameters_ = sweep.parameters;
  plan.outer_ = sweep.outer;
  for (const auto& p : sweep.columns()) {
    plan.names.push_back(p.path);
    plan.units.push_back(p.unit);
  }
  const size_t P = plan.names.size();
  const long long n = plan_size(sweep, limit);
  plan.samples = n;
  if (sweep.copula) plan.copula_ = std::make_shared<const GaussianCopula>(*sweep.copula);
  if (sweep.method == SweepMethod::sobol_sequence) {
    if (P < 1 || P > static_cast<size_t>(SweepDefinition::kMaxSobolDimensions))
      throw std::invalid_argument("sample plan: a Sobol sequence takes 1.." +
                                  std::to_string(SweepDefinition::kMaxSobolDimensions) + " parameters, not " +
                                  std::to_string(P));
    plan.sobol_ = std::make_shared<const SobolSequence>(SobolSequence{boost::random::sobol(P)});
  }
  if (sweep.method == SweepMethod::sobol) {
    if (P < 1 || 2 * P > static_cast<size_t>(SweepDefinition::kMaxSobolDimensions))
      throw std::invalid_argument("sample plan: a sobol design takes 1.." +
                                  std::to_string(SweepDefinition::kMaxSobolDimensions / 2) + " parameters, not " +
                                  std::to_string(P));
    plan.saltelli_ = std::make_shared<const SaltelliDesign>(P, seed);
    plan.bootstrap_ = sweep.bootstrap;
  }
  if (sweep.method == SweepMethod::morris) {
    plan.morris_ = std::make_shared<const MorrisDesign>(MorrisDesign{P, sweep.morris_levels, seed});
    plan.morris_levels_ = sweep.morris_levels;
    plan.bootstrap_ = sweep.bootstrap;
  }
  if (sweep.method != SweepMethod::latin_hypercube) return plan;

  plan.stored_.assign(static_cast<size_t>(n) * P, 0.0);
  for (size_t j = 0; j < P; ++j) {
    std::vector<long long> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    RandomStream shuffle(seed, (uint64_t{1} << 62) + j);
    for (long long k = n - 1; k > 0; --k) {
      const long long r = static_cast<long long>(shuffle.next_u64() % static_cast<uint64_t>(k + 1));
      std::swap(perm[k], perm[r]);
    }
    for (long long i = 0; i < n; ++i) {
      RandomStream s(plan.seed(i));
      for (size_t skip = 0; skip < j; ++skip) s.next_u64();  // draw j of the sample's stream
      plan.stored_[static_cast<size_t>(i) * P + j] = (static_cast<double>(perm[i]) + s.open_uniform()) / static_cast<double>(n);
    }
  }
  for (long long i = 0; i < n; ++i) {  // the stored u of each sample become its values
    const auto first = plan.stored_.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(i) * P);
    const std::vector<double> values =
        values_from_uniforms(sweep.parameters, plan.copula_.get(), std::vector<double>(first, first + static_cast<std::ptrdiff_t>(P)));
    std::copy(values.begin(), values.end(), first);
  }
  return plan;
}

}  // namespace buckle::study
