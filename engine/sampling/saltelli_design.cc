#include "engine/sampling/saltelli_design.h"

#include <bitset>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/numerics/random_stream.h"

namespace buckle::study {
namespace {

double unit_of(uint64_t y) { return (static_cast<double>(y >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace

std::size_t saltelli_dimension(std::size_t n_parameters, std::size_t role, std::size_t j) {
  if (role == 1 || role == 2 + j) return n_parameters + j;
  return j;
}

SaltelliDesign::SaltelliDesign(std::size_t n_parameters, uint64_t study_seed)
    : n_parameters_(n_parameters), engine_(n_parameters >= 1 ? 2 * n_parameters : 2) {
  if (n_parameters < 1) throw std::invalid_argument("Saltelli design: needs at least one parameter");
  const std::size_t dims = 2 * n_parameters;
  rows_.assign(dims * 64, 0);
  shifts_.assign(dims, 0);
  RandomStream s(study_seed, kScrambleStream);
  for (std::size_t d = 0; d < dims; ++d) {
    // Output digit at bit q (q = 63: the most significant, digit b = 64 - q) depends on input
    // bits q (the unit diagonal) and above (random).
    rows_[d * 64 + 63] = uint64_t{1} << 63;
    for (int q = 62; q >= 0; --q) {
      const uint64_t above = ~uint64_t{0} << (q + 1);
      rows_[d * 64 + static_cast<std::size_t>(q)] = (s.next_u64() & above) | (uint64_t{1} << q);
    }
    shifts_[d] = s.next_u64();
  }
}

uint64_t SaltelliDesign::raw(long long k, std::size_t d) const {
  if (k == 0) return 0;
  boost::random::sobol e = engine_;
  e.seed(static_cast<boost::uint_least64_t>(k - 1));
  e.discard(d);
  return static_cast<uint64_t>(e());
}

uint64_t SaltelliDesign::scramble(uint64_t x, std::size_t d) const {
  uint64_t y = 0;
  const uint64_t* row = &rows_[d * 64];
  for (int q = 0; q < 64; ++q)
    y |= static_cast<uint64_t>(std::bitset<64>(row[q] & x).count() & 1u) << q;
  return y ^ shifts_[d];
}

uint64_t SaltelliDesign::scrambled(long long k, std::size_t d) const {
  if (k < 0 || d >= 2 * n_parameters_)
    throw std::out_of_range("Saltelli design: no coordinate " + std::to_string(d) + " of point " + std::to_string(k));
  return scramble(raw(k, d), d);
}

double SaltelliDesign::point_unit(long long k, std::size_t d) const { return unit_of(scrambled(k, d)); }

double SaltelliDesign::unit(long long i, std::size_t j) const {
  if (i < 0 || j >= n_parameters_)
    throw std::out_of_range("Saltelli design: no value for plan index " + std::to_string(i) + ", parameter " +
                            std::to_string(j));
  const long long group = i / static_cast<long long>(n_parameters_ + 2);
  const auto role = static_cast<std::size_t>(i % static_cast<long long>(n_parameters_ + 2));
  return point_unit(group, saltelli_dimension(n_parameters_, role, j));
}

std::vector<double> SaltelliDesign::unit_row(long long i) const {
  if (i < 0) throw std::out_of_range("Saltelli design: no plan index " + std::to_string(i));
  const long long group = i / static_cast<long long>(n_parameters_ + 2);
  const auto role = static_cast<std::size_t>(i % static_cast<long long>(n_parameters_ + 2));
  std::vector<uint64_t> x(2 * n_parameters_, 0);  // the whole point, one pass of the engine
  if (group > 0) {
    boost::random::sobol e = engine_;
    e.seed(static_cast<boost::uint_least64_t>(group - 1));
    for (uint64_t& v : x) v = static_cast<uint64_t>(e());
  }
  std::vector<double> u(n_parameters_);
  for (std::size_t j = 0; j < n_parameters_; ++j) {
    const std::size_t d = saltelli_dimension(n_parameters_, role, j);
    u[j] = unit_of(scramble(x[d], d));
  }
  return u;
}

}  // namespace buckle::study
