#include "engine/io/summary.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/io/sobol_summary.h"
#include "engine/io/nested_summary.h"
#include "engine/io/morris_effects.h"

namespace buckle::io {
namespace {

// h = (n - 1) p and its floor: Q(p) interpolates between order statistics lo and lo + 1.
struct QuantilePosition {
  double h;
  std::size_t lo;
};
QuantilePosition quantile_position(std::size_t n, double level) {
  const double h = (static_cast<double>(n) - 1) * level;
  return {h, static_cast<std::size_t>(std::floor(h))};
}
// Q(p) of n >= 1 order statistics x(0) <= ... <= x(n - 1).
template <class X>
double quantile_of(std::size_t n, double level, X&& x) {
  const QuantilePosition q = quantile_position(n, level);
  if (q.lo + 1 >= n) return x(n - 1);
  const double x_lo = x(q.lo);
  return x_lo + (q.h - static_cast<double>(q.lo)) * (x(q.lo + 1) - x_lo);
}

// A value and its position among the values it was sorted with.
struct KeyedIndex {
  double key;
  std::size_t index;
};

// The values (none NaN) as records sorted by key, equal keys (-0.0 and 0.0 among them) by
// index: a total order, so min, max and the order statistics do not depend on the sort.
std::vector<KeyedIndex> sorted_values(const std::vector<double>& values) {
  std::vector<KeyedIndex> s(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) s[i] = {values[i], i};
  std::sort(s.begin(), s.end(), [](const KeyedIndex& a, const KeyedIndex& b) {
    return a.key < b.key || (!(b.key < a.key) && a.index < b.index);
  });
  return s;
}

// Statistics of sorted records' keys, two passes in sorted order.
QuantityStats describe_sorted(const std::vector<KeyedIndex>& sorted, const std::vector<double>& levels) {
  QuantityStats s;
  s.quantile_levels = levels;
  s.quantiles.assign(levels.size(), kNotEvaluated);
  s.count = static_cast<int64_t>(sorted.size());
  if (sorted.empty()) return s;
  const std::size_t n = sorted.size();
  double sum = 0;
  for (const KeyedIndex& r : sorted) sum += r.key;
  s.min = sorted.front().key;
  s.max = sorted.back().key;
  s.mean = sum / static_cast<double>(n);
  if (n >= 2) {
    double ss = 0;  // two-pass: sum of squared deviations from the mean
    for (const KeyedIndex& r : sorted) {
      const double d = r.key - s.mean;
      ss += d * d;
    }
    s.std = std::sqrt(ss / (static_cast<double>(n) - 1));
  }
  for (std::size_t k = 0; k < levels.size(); ++k)
    s.quantiles[k] = quantile_of(n, levels[k], [&](std::size_t i) { return sorted[i].key; });
  return s;
}

// The average ranks (1-based; ties share the mean of the ranks they span) of sorted records,
// by index.
std::vector<double> ranks_by_index(const std::vector<KeyedIndex>& sorted) {
  std::vector<double> ranks(sorted.size());
  for (std::size_t first = 0, end = 0; first < sorted.size(); first = end) {
    while (end < sorted.size() && sorted[end].key == sorted[first].key) ++end;
    const double rank = 0.5 * static_cast<double>(first + end + 1);  // mean of first+1 .. end
    for (std::size_t k = first; k < end; ++k) ranks[sorted[k].index] = rank;
  }
  return ranks;
}
std::vector<double> ranks_of(const std::vector<double>& values) { return ranks_by_index(sorted_values(values)); }

// Pearson correlation of two rank columns of the same rows. The mean rank is (n + 1) / 2
// exactly (ranks sum to n (n + 1) / 2 whatever the ties).
double pearson_of_ranks(const std::vector<double>& rx, const std::vector<double>& ry) {
  if (rx.size() != ry.size()) throw std::logic_error("spearman: rank columns differ in length");
  if (rx.size() < 2) return kNotEvaluated;
  const double m = 0.5 * static_cast<double>(rx.size() + 1);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    const double dx = rx[i] - m, dy = ry[i] - m;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx == 0 || syy == 0) return kNotEvaluated;
  return sxy / std::sqrt(sxx * syy);
}

void check_levels(const std::vector<double>& levels) {
  for (double q : levels)
    if (!(q >= 0 && q <= 1)) throw std::invalid_argument("summarize: quantile level " + std::to_string(q) + " is not in [0, 1]");
}

double quantity(const RowBlock& b, std::size_t k, std::size_t q) { return b.values[q][k]; }
bool counts(const RowBlock& b, std::size_t k, std::size_t q) {
  return b.state[k] == RowState::ok && std::isfinite(quantity(b, k, q));
}

// Reads the blocks of rows that start at `firsts` (of for_each_block's partition).
template <class F>
void for_blocks(const RowSource& rows, const std::vector<int64_t>& firsts, int parameter, F&& f) {
  RowBlock block;
  for (const int64_t first : firsts) {
    rows.read(first, std::min<int64_t>(kBlockRows, rows.rows() - first), parameter, block);
    f(first, static_cast<const RowBlock&>(block));
  }
}

// /summary/copula: the copula columns' values over the completed rows, one read per column.
CopulaSummary copula_summary(const RowSource& rows, const CopulaLayout& copula) {
  CopulaSummary c;
  c.layout = copula;
  const std::size_t k = copula.columns.size();
  std::vector<std::vector<double>> ranks(k);
  for (std::size_t a = 0; a < k; ++a) {
    if (copula.columns[a] >= rows.n_parameters())
      throw std::invalid_argument("summarize: copula column " + std::to_string(copula.columns[a]) + " of " +
                                  std::to_string(rows.n_parameters()) + " parameters");
    std::vector<double> x;
    for_each_block(rows, static_cast<int>(copula.columns[a]), [&](int64_t, const RowBlock& b) {
      for (std::size_t r = 0; r < b.state.size(); ++r)
        if (b.state[r] != RowState::not_completed) x.push_back(b.parameter[r]);
    });
    c.n = static_cast<int64_t>(x.size());
    ranks[a] = ranks_of(x);
  }
  c.realised_rank_correlation.assign(k * k, kNotEvaluated);
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = 0; b <= a; ++b) {
      double rho = pearson_of_ranks(ranks[a], ranks[b]);
      if (a == b && !std::isnan(rho)) rho = 1;  // not sxx / sqrt(sxx^2), which may round
      c.realised_rank_correlation[a * k + b] = c.realised_rank_correlation[b * k + a] = rho;
    }
  return c;
}

}  // namespace

double quantile_linear(const std::vector<double>& sorted, double level) {
  if (sorted.empty()) return kNotEvaluated;
  return quantile_of(sorted.size(), level, [&](std::size_t i) { return sorted[i]; });
}

QuantityStats describe_values(const std::vector<double>& values, const std::vector<double>& levels) {
  return describe_sorted(sorted_values(values), levels);
}

std::vector<double> average_ranks(const std::vector<double>& values) { return ranks_of(values); }

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("spearman: x and y differ in length");
  if (x.size() < 2) return kNotEvaluated;
  return pearson_of_ranks(ranks_of(x), ranks_of(y));
}

SummaryData summarize(const RowSource& rows, const std::vector<double>& levels, const DesignLayout& design) {
  check_levels(levels);
  const std::size_t n_parameters = rows.n_parameters();
  SummaryData s;  // one quantity per summarised output (sample_outputs.h)
  const std::size_t n_quantities = s.quantities.size();

  // One read for the counts and all quantities. The per-parameter reads skip the blocks where
  // no row counts (a run's early summaries).
  std::vector<std::vector<double>> values(n_quantities);
  auto counted = [&values] {
    std::size_t n = 0;
    for (const std::vector<double>& v : values) n += v.size();
    return n;
  };
  std::vector<int64_t> counted_blocks;
  for_each_block(rows, RowSource::kNoParameter, [&](int64_t first, const RowBlock& b) {
    const std::size_t before = counted();
    for (std::size_t k = 0; k < b.state.size(); ++k) {
      if (b.state[k] == RowState::not_completed) continue;
      ++s.n_completed;
      if (b.state[k] == RowState::ok) ++s.n_ok;
      if (b.state[k] == RowState::error) ++s.n_error;
      for (std::size_t q = 0; q < n_quantities; ++q)
        if (counts(b, k, q)) values[q].push_back(quantity(b, k, q));
    }
    if (counted() > before) counted_blocks.push_back(first);
  });
  // The quantity's ranks over all rows that count serve every parameter that is finite there.
  std::vector<std::vector<double>> quantity_ranks(n_quantities);
  for (std::size_t q = 0; q < n_quantities; ++q) {
    const std::vector<KeyedIndex> sorted = sorted_values(values[q]);
    s.quantities[q].stats = describe_sorted(sorted, levels);
    quantity_ranks[q] = ranks_by_index(sorted);
    std::vector<double>().swap(values[q]);
    s.quantities[q].spearman.assign(n_parameters, kNotEvaluated);
    s.quantities[q].spearman_n.assign(n_parameters, 0);
    s.quantities[q].spearman_ci.assign(n_parameters, spearman_interval(kNotEvaluated, 0));
  }

  // Per parameter one read for all quantities: the parameter where it is finite and the
  // quantity there (ranked anew only if the parameter is not finite everywhere).
  for (std::size_t j = 0; j < n_parameters; ++j) {
    std::vector<std::vector<double>> x(n_quantities), y(n_quantities);
    for (std::size_t q = 0; q < n_quantities; ++q) {
      x[q].reserve(quantity_ranks[q].size());
      y[q].reserve(quantity_ranks[q].size());
    }
    for_blocks(rows, counted_blocks, static_cast<int>(j), [&](int64_t, const RowBlock& b) {
      for (std::size_t k = 0; k < b.state.size(); ++k)
        for (std::size_t q = 0; q < n_quantities; ++q)
          if (counts(b, k, q) && std::isfinite(b.parameter[k])) {
            x[q].push_back(b.parameter[k]);
            y[q].push_back(quantity(b, k, q));
          }
    });
    for (std::size_t q = 0; q < n_quantities; ++q) {
      SummarisedQuantity& sq = s.quantities[q];
      sq.spearman_n[j] = static_cast<int64_t>(x[q].size());
      if (x[q].size() < 2) continue;
      const bool all_finite = x[q].size() == quantity_ranks[q].size();
      sq.spearman[j] = pearson_of_ranks(ranks_of(x[q]), all_finite ? quantity_ranks[q] : ranks_of(y[q]));
      sq.spearman_ci[j] = spearman_interval(sq.spearman[j], sq.spearman_n[j]);
    }
  }
  if (design.kind == DesignKind::saltelli) s.sobol = sobol_summary(rows, design);
  if (design.kind == DesignKind::nested) s.nested = summarize_nested(rows, levels, design, &describe_values);
  if (design.kind == DesignKind::morris) s.morris = morris_summary(rows, design);
  if (design.copula.present()) s.copula = copula_summary(rows, design.copula);
  return s;
}

SummaryData summarize(const std::vector<SampleRow>& rows, std::size_t n_parameters, const std::vector<double>& levels,
                      const DesignLayout& design) {
  return summarize(SampleRowsSource(rows, n_parameters), levels, design);
}

}  // namespace buckle::io
