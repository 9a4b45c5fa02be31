#include "engine/io/morris_effects.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace buckle::io {
namespace {

// Q(level) of sorted values, linear between order statistics (numpy.quantile 'linear').
double sorted_quantile(const std::vector<double>& sorted, double level) {
  const double h = (static_cast<double>(sorted.size()) - 1) * level;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

}  // namespace

double elementary_effect(double f_before, double f_after, int direction, double delta) {
  return (f_after - f_before) / (direction * delta);
}

MorrisQuantity morris_measures(const std::vector<double>& effects, std::size_t P, int64_t bootstrap,
                               uint64_t bootstrap_key) {
  if (P == 0 || effects.size() % P != 0) throw std::invalid_argument("morris_measures: effects are not T x P");
  const std::size_t T = effects.size() / P;
  MorrisQuantity m;
  m.mu.assign(P, kNotEvaluated);
  m.mu_star.assign(P, kNotEvaluated);
  m.sigma.assign(P, kNotEvaluated);
  m.count.assign(P, 0);
  m.mu_star_ci.assign(P, {kNotEvaluated, kNotEvaluated});
  for (std::size_t j = 0; j < P; ++j) {
    double sum = 0, sum_abs = 0;
    int64_t n = 0;
    for (std::size_t t = 0; t < T; ++t) {
      const double e = effects[t * P + j];
      if (std::isnan(e)) continue;
      sum += e;
      sum_abs += std::abs(e);
      ++n;
    }
    m.count[j] = n;
    if (n == 0) continue;
    m.mu[j] = sum / static_cast<double>(n);
    m.mu_star[j] = sum_abs / static_cast<double>(n);
    if (n < 2) continue;
    double ss = 0;
    for (std::size_t t = 0; t < T; ++t) {
      const double e = effects[t * P + j];
      if (!std::isnan(e)) ss += (e - m.mu[j]) * (e - m.mu[j]);
    }
    m.sigma[j] = std::sqrt(ss / static_cast<double>(n - 1));
  }
  if (bootstrap <= 0 || T == 0) return m;
  std::mt19937_64 draws(bootstrap_key);
  std::vector<std::vector<double>> replicates(P);
  std::vector<double> sum(P);
  std::vector<int64_t> n(P);
  for (int64_t b = 0; b < bootstrap; ++b) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(n.begin(), n.end(), 0);
    for (std::size_t k = 0; k < T; ++k) {
      const std::size_t t = static_cast<std::size_t>(draws() % T);
      for (std::size_t j = 0; j < P; ++j) {
        const double e = effects[t * P + j];
        if (std::isnan(e)) continue;
        sum[j] += std::abs(e);
        ++n[j];
      }
    }
    for (std::size_t j = 0; j < P; ++j)
      if (n[j] > 0) replicates[j].push_back(sum[j] / static_cast<double>(n[j]));
  }
  for (std::size_t j = 0; j < P; ++j) {
    std::vector<double>& r = replicates[j];
    if (r.empty()) continue;
    std::sort(r.begin(), r.end());
    m.mu_star_ci[j] = {sorted_quantile(r, kMorrisIntervalLow), sorted_quantile(r, kMorrisIntervalHigh)};
  }
  return m;
}

std::vector<double> morris_effects(const std::vector<double>& values, const DesignLayout& design) {
  const std::size_t P = design.n_parameters;
  if (P == 0 || !design.morris_steps || design.morris_levels < 2)
    throw std::logic_error("morris_effects: the design has no Morris steps");
  const std::size_t per = P + 1;
  const std::size_t T = (values.size() + per - 1) / per;
  const int p = design.morris_levels;
  const double delta = static_cast<double>(p) / (2.0 * (p - 1));
  std::vector<double> effects(T * P, kNotEvaluated);
  for (std::size_t t = 0; t < T; ++t) {
    const std::vector<MorrisStep> steps = design.morris_steps(static_cast<long long>(t));
    if (steps.size() != P) throw std::logic_error("morris_effects: a trajectory without P steps");
    for (std::size_t s = 0; s < P; ++s) {
      const std::size_t i = t * per + s;
      if (i + 1 >= values.size()) break;  // a partial trajectory (--samples): its whole steps only
      const double before = values[i], after = values[i + 1];
      if (std::isnan(before) || std::isnan(after)) continue;
      effects[t * P + steps[s].factor] = elementary_effect(before, after, steps[s].direction, delta);
    }
  }
  return effects;
}

MorrisSummary morris_summary(const RowSource& rows, const DesignLayout& design) {
  if (design.plan_samples < 0) throw std::logic_error("morris_summary: negative plan size");
  const auto n = static_cast<std::size_t>(design.plan_samples);
  const std::vector<std::string>& names = morris_quantities();
  std::vector<std::vector<double>> values(names.size(), std::vector<double>(n, kNotEvaluated));
  for_each_design_block(rows, names, [&](int64_t, const DesignBlock& block) {
    for (std::size_t k = 0; k < block.state.size(); ++k) {
      if (block.state[k] != RowState::ok) continue;
      const int64_t i = block.index[k];
      if (i < 0 || static_cast<std::size_t>(i) >= n)
        throw std::invalid_argument("morris summary: row of sample " + std::to_string(i) + " outside the plan of " +
                                    std::to_string(n) + " samples");
      for (std::size_t q = 0; q < names.size(); ++q)
        if (std::isfinite(block.values[q][k])) values[q][static_cast<std::size_t>(i)] = block.values[q][k];
    }
  });
  MorrisSummary s;
  s.levels = design.morris_levels;
  s.trajectories = static_cast<int64_t>((n + design.n_parameters) / (design.n_parameters + 1));
  s.bootstrap = design.bootstrap;
  for (std::size_t q = 0; q < names.size(); ++q) {
    MorrisQuantity m = morris_measures(morris_effects(values[q], design), design.n_parameters, design.bootstrap,
                                       design.morris_bootstrap_key + q);
    m.name = names[q];
    s.quantities.push_back(std::move(m));
  }
  return s;
}

}  // namespace buckle::io
