#include "engine/sampling/sampling.h"

#include <boost/random/sobol.hpp>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "engine/sampling/morris_design.h"
#include "engine/sampling/random_stream.h"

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

}  // namespace

io::DesignLayout SamplePlan::design_layout() const {
  io::DesignLayout d;
  d.seed = study_seed_;
  d.bootstrap = bootstrap_;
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
      d.outer_points = 1;
      for (const SweepParameter& p : outer_) d.outer_points *= static_cast<long long>(p.values.size());
      d.groups = samples / d.outer_points;
      break;
    }
    default: break;
  }
  return d;
}

uint64_t SamplePlan::seed(long long sample) const {
  return RandomStream(study_seed_, static_cast<uint64_t>(sample)).key();
}

double SamplePlan::value(long long i, size_t j) const {
  if (i < 0 || i >= samples || j >= names.size())
    throw std::out_of_range("sample plan: no value for sample " + std::to_string(i) + ", parameter " +
                            std::to_string(j));
  switch (method) {
    case SweepMethod::single: return parameters_[j].nominal;
    case SweepMethod::grid: return parameters_[j].values[grid_position(parameters_, i, j)];
    case SweepMethod::monte_carlo: {
      RandomStream s(seed(i));
      double u = 0;
      for (size_t k = 0; k <= j; ++k) u = s.open_uniform();  // draw j of the sample's stream
      return quantile(parameters_[j].distribution, u);
    }
    case SweepMethod::latin_hypercube: return stored_[static_cast<size_t>(i) * names.size() + j];
    case SweepMethod::sobol_sequence: {
      boost::random::sobol e = sobol_at(*sobol_, i);
      e.discard(j);  // coordinate j of the point
      return quantile(parameters_[j].distribution, sobol_unit(e()));
    }
    case SweepMethod::morris: return quantile(parameters_[j].distribution, morris_->unit_point(i)[j]);
    case SweepMethod::sobol:
    case SweepMethod::nested: throw std::logic_error(std::string("sample plan: ") + to_string(method) + " has no plan yet");
  }
  return 0.0;
}

std::vector<double> SamplePlan::row(long long i) const {
  std::vector<double> r(names.size());
  if (method == SweepMethod::monte_carlo && i >= 0 && i < samples) {  // one pass over the stream
    RandomStream s(seed(i));
    for (size_t j = 0; j < r.size(); ++j) r[j] = quantile(parameters_[j].distribution, s.open_uniform());
    return r;
  }
  if (method == SweepMethod::sobol_sequence && i >= 0 && i < samples) {  // one point
    boost::random::sobol e = sobol_at(*sobol_, i);
    for (size_t j = 0; j < r.size(); ++j) r[j] = quantile(parameters_[j].distribution, sobol_unit(e()));
    return r;
  }
  if (method == SweepMethod::morris && i >= 0 && i < samples) {  // one trajectory
    const std::vector<double> u = morris_->unit_point(i);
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
      sweep.method != SweepMethod::morris)  // morris: the first N rows, as a grid
    n = limit;
  return n;
}

SamplePlan build_plan(const SweepDefinition& sweep, uint64_t seed, long long limit) {
  SamplePlan plan;
  plan.method = sweep.method;
  plan.study_seed_ = seed;
  plan.parameters_ = sweep.parameters;
  for (const auto& p : sweep.parameters) {
    plan.names.push_back(p.path);
    plan.units.push_back(p.unit);
  }
  const size_t P = plan.names.size();
  const long long n = plan_size(sweep, limit);
  plan.samples = n;
  if (sweep.method == SweepMethod::sobol_sequence) {
    if (P < 1 || P > static_cast<size_t>(SweepDefinition::kMaxSobolDimensions))
      throw std::invalid_argument("sample plan: a Sobol sequence takes 1.." +
                                  std::to_string(SweepDefinition::kMaxSobolDimensions) + " parameters, not " +
                                  std::to_string(P));
    plan.sobol_ = std::make_shared<const SobolSequence>(SobolSequence{boost::random::sobol(P)});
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
      const double u = (static_cast<double>(perm[i]) + s.open_uniform()) / static_cast<double>(n);
      plan.stored_[static_cast<size_t>(i) * P + j] = quantile(sweep.parameters[j].distribution, u);
    }
  }
  return plan;
}

}  // namespace buckle::study
