#include "engine/io/summary.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace buckle::io {

double quantile_linear(const std::vector<double>& sorted, double level) {
  if (sorted.empty()) return kNotEvaluated;
  const double h = (static_cast<double>(sorted.size()) - 1) * level;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

QuantityStats describe_values(std::vector<double> values, const std::vector<double>& levels) {
  QuantityStats s;
  s.quantile_levels = levels;
  s.quantiles.assign(levels.size(), kNotEvaluated);
  s.count = static_cast<int64_t>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() >= 2) {
    double ss = 0;  // two-pass: sum of squared deviations from the mean
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / (n - 1));
  }
  s.min = values.front();
  s.max = values.back();
  for (std::size_t k = 0; k < levels.size(); ++k) s.quantiles[k] = quantile_linear(values, levels[k]);
  return s;
}

std::vector<double> average_ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && values[order[j]] == values[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = rank;
    i = j;
  }
  return ranks;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("spearman: x and y differ in length");
  if (x.size() < 2) return kNotEvaluated;
  const std::vector<double> rx = average_ranks(x), ry = average_ranks(y);
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n;
  const double my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx == 0 || syy == 0) return kNotEvaluated;
  return sxy / std::sqrt(sxx * syy);
}

SummaryColumns::SummaryColumns(std::size_t rows, std::size_t n_parameters, ParameterLookup parameters)
    : n_parameters_(n_parameters),
      parameters_(std::move(parameters)),
      status_(rows, kNotCompleted),
      F_max_(rows, kNotEvaluated),
      F_max_eigen_(rows, kNotEvaluated) {}

void SummaryColumns::set(std::size_t p, const SampleRow& r) {
  if (r.parameters.size() != n_parameters_)
    throw std::invalid_argument("summarize: sample " + std::to_string(r.index) + " has " +
                                std::to_string(r.parameters.size()) + " parameters, expected " +
                                std::to_string(n_parameters_));
  status_.at(p) = r.status == "ok" ? kOk : r.status == "error" ? kError : kOther;
  F_max_[p] = r.F_max_N;
  F_max_eigen_[p] = r.F_max_eigen_N;
}

SummaryData summarize(const SummaryColumns& rows, const std::vector<double>& levels) {
  for (double q : levels)
    if (!(q >= 0 && q <= 1)) throw std::invalid_argument("summarize: quantile level " + std::to_string(q) + " is not in [0, 1]");
  const std::size_t n_parameters = rows.n_parameters();
  SummaryData s;
  for (std::size_t p = 0; p < rows.rows(); ++p) {
    if (!rows.completed(p)) continue;
    ++s.n_completed;
    if (rows.ok(p)) ++s.n_ok;
    if (rows.error(p)) ++s.n_error;
  }
  using Field = double (SummaryColumns::*)(std::size_t) const;
  const Field fields[2] = {&SummaryColumns::F_max_N, &SummaryColumns::F_max_eigen_N};
  QuantityStats* stats[2] = {&s.F_max_N, &s.F_max_eigen_N};
  std::vector<double>* rho[2] = {&s.spearman_F_max, &s.spearman_F_max_eigen};
  auto counts = [&](std::size_t p, int q) { return rows.ok(p) && std::isfinite((rows.*fields[q])(p)); };
  for (int q = 0; q < 2; ++q) {
    std::vector<double> values;
    for (std::size_t p = 0; p < rows.rows(); ++p)
      if (counts(p, q)) values.push_back((rows.*fields[q])(p));
    *stats[q] = describe_values(std::move(values), levels);
    rho[q]->assign(n_parameters, kNotEvaluated);
  }
  // Per parameter one pass over the rows, each value looked up once for both quantities.
  for (std::size_t j = 0; j < n_parameters; ++j) {
    std::vector<double> x[2], y[2];
    for (std::size_t p = 0; p < rows.rows(); ++p) {
      const bool use[2] = {counts(p, 0), counts(p, 1)};
      if (!use[0] && !use[1]) continue;
      const double v = rows.parameter(p, j);
      if (!std::isfinite(v)) continue;
      for (int q = 0; q < 2; ++q)
        if (use[q]) {
          x[q].push_back(v);
          y[q].push_back((rows.*fields[q])(p));
        }
    }
    for (int q = 0; q < 2; ++q) (*rho[q])[j] = spearman(x[q], y[q]);
  }
  return s;
}

SummaryData summarize(const std::vector<SampleRow>& rows, std::size_t n_parameters,
                      const std::vector<double>& levels) {
  SummaryColumns columns(rows.size(), n_parameters,
                         [&rows](std::size_t p, std::size_t j) { return rows[p].parameters[j]; });
  for (std::size_t p = 0; p < rows.size(); ++p) columns.set(p, rows[p]);
  return summarize(columns, levels);
}

}  // namespace buckle::io
