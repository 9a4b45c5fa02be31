#include "engine/sampling/morris_design.h"

#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/numerics/random_stream.h"

namespace buckle::study {

MorrisTrajectory MorrisDesign::trajectory(long long t) const {
  if (levels < 2 || levels % 2 != 0) throw std::logic_error("morris design: levels must be even and >= 2");
  if (t < 0) throw std::out_of_range("morris design: trajectory " + std::to_string(t));
  RandomStream s(seed, kMorrisTrajectoryStream + static_cast<uint64_t>(t));
  const auto half = static_cast<uint64_t>(levels / 2);
  MorrisTrajectory tr;
  tr.base.resize(factors);
  for (int& b : tr.base) b = static_cast<int>(s.next_u64() % half);
  tr.order.resize(factors);
  std::iota(tr.order.begin(), tr.order.end(), std::size_t{0});
  for (std::size_t k = factors; k-- > 1;) std::swap(tr.order[k], tr.order[s.next_u64() % (k + 1)]);
  tr.position.resize(factors);
  for (std::size_t k = 0; k < factors; ++k) tr.position[tr.order[k]] = k;
  tr.direction.resize(factors);
  for (int& d : tr.direction) d = (s.next_u64() & 1) != 0 ? 1 : -1;
  return tr;
}

std::vector<double> MorrisDesign::point(long long i) const {
  const auto per = static_cast<long long>(factors + 1);
  const MorrisTrajectory tr = trajectory(i / per);
  const auto s = static_cast<std::size_t>(i % per);
  std::vector<double> v(factors);
  for (std::size_t j = 0; j < factors; ++j)
    v[j] = static_cast<double>(tr.level(s, j, levels / 2)) / static_cast<double>(levels - 1);
  return v;
}

std::vector<double> MorrisDesign::unit_point(long long i) const {
  const auto per = static_cast<long long>(factors + 1);
  const MorrisTrajectory tr = trajectory(i / per);
  const auto s = static_cast<std::size_t>(i % per);
  std::vector<double> u(factors);  // (v (p-1) + 1/2) / p = (level + 1/2) / p
  for (std::size_t j = 0; j < factors; ++j) u[j] = (tr.level(s, j, levels / 2) + 0.5) / static_cast<double>(levels);
  return u;
}

std::vector<io::MorrisStep> MorrisDesign::steps(long long t) const {
  const MorrisTrajectory tr = trajectory(t);
  std::vector<io::MorrisStep> out(factors);
  for (std::size_t k = 0; k < factors; ++k) out[k] = {tr.order[k], tr.direction[tr.order[k]]};
  return out;
}

}  // namespace buckle::study
