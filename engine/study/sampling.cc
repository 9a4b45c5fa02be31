#include "engine/study/sampling.h"

#include <numeric>
#include <stdexcept>

#include "engine/study/random_stream.h"

namespace buckle::study {

SamplePlan build_plan(const SweepDefinition& sweep, uint64_t seed, long long limit) {
  SamplePlan plan;
  plan.method = sweep.method;
  for (const auto& p : sweep.parameters) {
    plan.names.push_back(p.path);
    plan.units.push_back(p.unit);
  }
  const size_t P = plan.names.size();
  long long n = sweep.sample_count();
  if (limit > 0) n = std::min(n, limit);
  if (limit > 0 && sweep.method != SweepMethod::grid && sweep.method != SweepMethod::single) n = limit;
  plan.samples = n;
  plan.values.assign(static_cast<size_t>(n) * P, 0.0);
  plan.seeds.resize(n);
  for (long long i = 0; i < n; ++i) plan.seeds[i] = RandomStream(seed, static_cast<uint64_t>(i)).key();

  switch (sweep.method) {
    case SweepMethod::single: break;
    case SweepMethod::grid:
      for (long long i = 0; i < n; ++i) {
        long long rest = i;
        for (size_t j = P; j-- > 0;) {
          const auto& v = sweep.parameters[j].values;
          const long long count = static_cast<long long>(v.size());
          plan.values[i * P + j] = v[rest % count];
          rest /= count;
        }
      }
      break;
    case SweepMethod::monte_carlo:
      for (long long i = 0; i < n; ++i) {
        RandomStream s(plan.seeds[i]);
        for (size_t j = 0; j < P; ++j)
          plan.values[i * P + j] = quantile(sweep.parameters[j].distribution, s.open_uniform());
      }
      break;
    case SweepMethod::latin_hypercube: {
      for (size_t j = 0; j < P; ++j) {
        std::vector<long long> perm(n);
        std::iota(perm.begin(), perm.end(), 0);
        RandomStream shuffle(seed, (uint64_t{1} << 62) + j);
        for (long long k = n - 1; k > 0; --k) {
          const long long r = static_cast<long long>(shuffle.next_u64() % static_cast<uint64_t>(k + 1));
          std::swap(perm[k], perm[r]);
        }
        for (long long i = 0; i < n; ++i) {
          RandomStream s(plan.seeds[i]);
          for (size_t skip = 0; skip < j; ++skip) s.next_u64();  // draw j of the sample's stream
          const double u = (static_cast<double>(perm[i]) + s.open_uniform()) / static_cast<double>(n);
          plan.values[i * P + j] = quantile(sweep.parameters[j].distribution, u);
        }
      }
      break;
    }
  }
  return plan;
}

}  // namespace buckle::study
