#include "engine/io/sobol_indices.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/numerics/random_stream.h"

namespace buckle::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_lengths(const std::vector<double>& f_A, const std::vector<double>& f_B,
                   const std::vector<std::vector<double>>& f_AB) {
  bool ok = f_B.size() == f_A.size();
  for (const std::vector<double>& f : f_AB) ok = ok && f.size() == f_A.size();
  if (!ok) throw std::invalid_argument("sobol_indices: f_A, f_B and f_AB differ in length");
}

// The estimators on groups pos[0 .. n-1] (the identity when pos is empty).
SobolEstimate estimate(const std::vector<double>& f_A, const std::vector<double>& f_B,
                       const std::vector<std::vector<double>>& f_AB, const std::vector<std::size_t>& pos) {
  const std::size_t P = f_AB.size();
  const std::size_t n = pos.empty() ? f_A.size() : pos.size();
  auto at = [&](std::size_t t) { return pos.empty() ? t : pos[t]; };
  SobolEstimate e;
  e.first_order.assign(P, kNaN);
  e.total.assign(P, kNaN);
  if (n < 2) return e;
  const double dn = static_cast<double>(n);
  double sum = 0, sum_A = 0, sum_B = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const std::size_t k = at(t);
    sum_A += f_A[k];
    sum_B += f_B[k];
    double s = f_A[k] + f_B[k];
    for (std::size_t j = 0; j < P; ++j) s += f_AB[j][k];
    sum += s;
  }
  const double mu = sum / (dn * static_cast<double>(P + 2));
  const double mean_A = sum_A / dn;
  double ss = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const double d = f_A[at(t)] - mean_A;
    ss += d * d;
  }
  const double V = ss / (dn - 1);
  if (!(V > 0)) return e;
  const double mean_yA = mean_A - mu, mean_yB = sum_B / dn - mu;
  for (std::size_t j = 0; j < P; ++j) {
    double dot = 0, sq = 0;
    for (std::size_t t = 0; t < n; ++t) {
      const std::size_t k = at(t);
      dot += (f_AB[j][k] - mu) * (f_B[k] - mu);
      const double d = f_AB[j][k] - f_A[k];
      sq += d * d;
    }
    e.first_order[j] = (dot / (dn - 1) - mean_yA * mean_yB) / V;
    e.total[j] = sq / (2 * dn - 1) / V;
  }
  return e;
}

// Q(p) of sorted values, numpy's 'linear' (Hyndman & Fan type 7), as summary.h's
// quantile_linear (summary.cc uses this file through sobol_summary.h, so it cannot include
// summary.h).
double quantile_sorted(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

std::array<double, 2> percentile_interval(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return {kNaN, kNaN};
  std::sort(values.begin(), values.end());
  return {quantile_sorted(values, 0.025), quantile_sorted(values, 0.975)};
}

}  // namespace

SobolEstimate sobol_indices(const std::vector<double>& f_A, const std::vector<double>& f_B,
                            const std::vector<std::vector<double>>& f_AB) {
  check_lengths(f_A, f_B, f_AB);
  return estimate(f_A, f_B, f_AB, {});
}

SobolIntervals sobol_indices_with_intervals(const std::vector<double>& f_A, const std::vector<double>& f_B,
                                            const std::vector<std::vector<double>>& f_AB, int64_t bootstrap,
                                            uint64_t seed) {
  check_lengths(f_A, f_B, f_AB);
  const std::size_t P = f_AB.size(), n = f_A.size();
  SobolIntervals r;
  r.estimate = estimate(f_A, f_B, f_AB, {});
  r.first_order_ci.assign(P, {kNaN, kNaN});
  r.total_ci.assign(P, {kNaN, kNaN});
  if (bootstrap <= 0 || n < 2) return r;
  std::vector<std::vector<double>> first(P), total(P);
  std::vector<std::size_t> pos(n);
  for (int64_t b = 0; b < bootstrap; ++b) {
    study::RandomStream s(seed, kSobolBootstrapStream + static_cast<uint64_t>(b));
    for (std::size_t& p : pos) p = static_cast<std::size_t>(s.next_u64() % n);
    const SobolEstimate e = estimate(f_A, f_B, f_AB, pos);
    for (std::size_t j = 0; j < P; ++j) {
      first[j].push_back(e.first_order[j]);
      total[j].push_back(e.total[j]);
    }
  }
  for (std::size_t j = 0; j < P; ++j) {
    r.first_order_ci[j] = percentile_interval(std::move(first[j]));
    r.total_ci[j] = percentile_interval(std::move(total[j]));
  }
  return r;
}

}  // namespace buckle::io
