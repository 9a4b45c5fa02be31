#include "engine/sampling/nested_design.h"

#include <stdexcept>
#include <string>

namespace buckle::study {

long long outer_point_count(const std::vector<SweepParameter>& outer) {
  long long n = 1;
  for (const SweepParameter& p : outer) n *= static_cast<long long>(p.values.size());
  return n;
}

NestedIndex nested_index(long long i, long long outer_points) {
  if (outer_points < 1 || i < 0)
    throw std::out_of_range("nested design: no index " + std::to_string(i) + " of " + std::to_string(outer_points) +
                            " outer points");
  return {i / outer_points, i % outer_points};
}

long long nested_plan_index(NestedIndex at, long long outer_points) { return at.inner * outer_points + at.outer; }

double outer_value(const std::vector<SweepParameter>& outer, long long o, std::size_t j) {
  if (j >= outer.size() || o < 0 || o >= outer_point_count(outer))
    throw std::out_of_range("nested design: no outer value " + std::to_string(j) + " at point " + std::to_string(o));
  long long rest = o;
  for (std::size_t k = outer.size(); k-- > j + 1;) rest /= static_cast<long long>(outer[k].values.size());
  return outer[j].values[static_cast<std::size_t>(rest % static_cast<long long>(outer[j].values.size()))];
}

}  // namespace buckle::study
