#include "engine/io/summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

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
// Q(p) from the order statistics x_lo and x_lo+1.
double interpolate(const QuantilePosition& q, double x_lo, double x_next) {
  return x_lo + (q.h - static_cast<double>(q.lo)) * (x_next - x_lo);
}

// Statistics of the keys of a by_key sorter, two passes over it in sorted order.
QuantityStats describe_sorted(const RecordSorter& sorted, const std::vector<double>& levels) {
  QuantityStats s;
  s.quantile_levels = levels;
  s.quantiles.assign(levels.size(), kNotEvaluated);
  s.count = sorted.size();
  if (s.count == 0) return s;
  const auto n = static_cast<std::size_t>(s.count);
  // The order statistics the quantiles need, by rank, filled in as the pass reaches them.
  std::map<std::size_t, double> order;
  for (double level : levels) {
    const QuantilePosition q = quantile_position(n, level);
    order[std::min(q.lo, n - 1)] = kNotEvaluated;
    order[std::min(q.lo + 1, n - 1)] = kNotEvaluated;
  }
  double sum = 0;
  std::size_t i = 0;
  auto wanted = order.begin();
  for (RecordSorter::Cursor c = sorted.cursor(); c.valid(); c.next(), ++i) {
    const double v = c.get().key;
    sum += v;
    if (i == 0) s.min = v;
    s.max = v;
    if (wanted != order.end() && wanted->first == i) (wanted++)->second = v;
  }
  s.mean = sum / static_cast<double>(n);
  if (n >= 2) {
    double ss = 0;  // two-pass: sum of squared deviations from the mean
    for (RecordSorter::Cursor c = sorted.cursor(); c.valid(); c.next()) {
      const double d = c.get().key - s.mean;
      ss += d * d;
    }
    s.std = std::sqrt(ss / (static_cast<double>(n) - 1));
  }
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const QuantilePosition q = quantile_position(n, levels[k]);
    s.quantiles[k] = q.lo + 1 >= n ? s.max : interpolate(q, order.at(q.lo), order.at(q.lo + 1));
  }
  return s;
}

// The average ranks (1-based; ties share the mean of the ranks they span) of the records of a
// by_key sorter, as a by_index sorter with the ranks as keys. A leading cursor counts each run
// of equal keys, a trailing one hands out their rank.
RecordSorter ranks_by_index(const RecordSorter& by_key, std::size_t run_records) {
  RecordSorter ranks(SortOrder::by_index, run_records);
  RecordSorter::Cursor trail = by_key.cursor(), lead = by_key.cursor();
  int64_t below = 0;  // records with a smaller key
  while (trail.valid()) {
    const double key = trail.get().key;
    int64_t equal = 0;
    for (; lead.valid() && lead.get().key == key; lead.next()) ++equal;
    const double rank = 0.5 * static_cast<double>(2 * below + equal + 1);  // mean of below+1 .. below+equal
    for (int64_t k = 0; k < equal; ++k, trail.next()) ranks.push({rank, trail.get().index});
    below += equal;
  }
  ranks.finish();
  return ranks;
}

// Pearson correlation of two rank columns given as by_index sorters over the same indices
// 0 .. n-1. The mean rank is (n + 1) / 2 exactly (ranks sum to n (n + 1) / 2 whatever the ties).
double pearson_of_ranks(const RecordSorter& rx, const RecordSorter& ry) {
  if (rx.size() != ry.size()) throw std::logic_error("spearman: rank columns differ in length");
  if (rx.size() < 2) return kNotEvaluated;
  const double m = 0.5 * static_cast<double>(rx.size() + 1);
  double sxy = 0, sxx = 0, syy = 0;
  RecordSorter::Cursor a = rx.cursor(), b = ry.cursor();
  for (; a.valid() && b.valid(); a.next(), b.next()) {
    if (a.get().index != b.get().index) throw std::logic_error("spearman: rank columns of different rows");
    const double dx = a.get().key - m, dy = b.get().key - m;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx == 0 || syy == 0) return kNotEvaluated;
  return sxy / std::sqrt(sxx * syy);
}

RecordSorter sorted_values(const std::vector<double>& values, std::size_t run_records) {
  RecordSorter s(SortOrder::by_key, run_records);
  for (std::size_t i = 0; i < values.size(); ++i) s.push({values[i], static_cast<int64_t>(i)});
  s.finish();
  return s;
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

}  // namespace

double quantile_linear(const std::vector<double>& sorted, double level) {
  if (sorted.empty()) return kNotEvaluated;
  const QuantilePosition q = quantile_position(sorted.size(), level);
  if (q.lo + 1 >= sorted.size()) return sorted.back();
  return interpolate(q, sorted[q.lo], sorted[q.lo + 1]);
}

QuantityStats describe_values(const std::vector<double>& values, const std::vector<double>& levels,
                              std::size_t run_records) {
  return describe_sorted(sorted_values(values, run_records), levels);
}

std::vector<double> average_ranks(const std::vector<double>& values, std::size_t run_records) {
  const RecordSorter ranks = ranks_by_index(sorted_values(values, run_records), run_records);
  std::vector<double> out(values.size());
  for (RecordSorter::Cursor c = ranks.cursor(); c.valid(); c.next())
    out[static_cast<std::size_t>(c.get().index)] = c.get().key;
  return out;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y, std::size_t run_records) {
  if (x.size() != y.size()) throw std::invalid_argument("spearman: x and y differ in length");
  if (x.size() < 2) return kNotEvaluated;
  return pearson_of_ranks(ranks_by_index(sorted_values(x, run_records), run_records),
                          ranks_by_index(sorted_values(y, run_records), run_records));
}

SummaryData summarize(const RowSource& rows, const std::vector<double>& levels, std::size_t run_records) {
  check_levels(levels);
  const std::size_t n_parameters = rows.n_parameters();
  SummaryData s;  // one quantity per summarised output (sample_outputs.h)
  const std::size_t n_quantities = s.quantities.size();
  auto counted = [](const std::vector<RecordSorter>& v) {
    int64_t n = 0;
    for (const RecordSorter& r : v) n += r.size();
    return n;
  };

  // One read for the counts and all quantities; rows are numbered densely among those that count.
  // The per-parameter reads skip the blocks where no row counts (a run's early summaries).
  std::vector<RecordSorter> values;
  for (std::size_t q = 0; q < n_quantities; ++q) values.emplace_back(SortOrder::by_key, run_records);
  std::vector<int64_t> counted_blocks;
  for_each_block(rows, RowSource::kNoParameter, [&](int64_t first, const RowBlock& b) {
    const int64_t before = counted(values);
    for (std::size_t k = 0; k < b.state.size(); ++k) {
      if (b.state[k] == RowState::not_completed) continue;
      ++s.n_completed;
      if (b.state[k] == RowState::ok) ++s.n_ok;
      if (b.state[k] == RowState::error) ++s.n_error;
      for (std::size_t q = 0; q < n_quantities; ++q)
        if (counts(b, k, q)) values[q].push({quantity(b, k, q), values[q].size()});
    }
    if (counted(values) > before) counted_blocks.push_back(first);
  });
  // The quantity's ranks over all rows that count serve every parameter that is finite there.
  std::vector<RecordSorter> quantity_ranks;
  for (std::size_t q = 0; q < n_quantities; ++q) {
    values[q].finish();
    s.quantities[q].stats = describe_sorted(values[q], levels);
    quantity_ranks.push_back(ranks_by_index(values[q], run_records));
    values[q] = RecordSorter(SortOrder::by_key, run_records);  // frees the sorted values
    s.quantities[q].spearman.assign(n_parameters, kNotEvaluated);
  }

  // Per parameter one read for all quantities.
  for (std::size_t j = 0; j < n_parameters; ++j) {
    const int column = static_cast<int>(j);
    std::vector<RecordSorter> x;
    std::vector<bool> all_finite(n_quantities, true);
    for (std::size_t q = 0; q < n_quantities; ++q) x.emplace_back(SortOrder::by_key, run_records);
    for_blocks(rows, counted_blocks, column, [&](int64_t, const RowBlock& b) {
      for (std::size_t k = 0; k < b.state.size(); ++k)
        for (std::size_t q = 0; q < n_quantities; ++q) {
          if (!counts(b, k, q)) continue;
          if (std::isfinite(b.parameter[k]))
            x[q].push({b.parameter[k], x[q].size()});
          else
            all_finite[q] = false;
        }
    });
    for (std::size_t q = 0; q < n_quantities; ++q) {
      x[q].finish();
      if (x[q].size() < 2) continue;
      const RecordSorter rx = ranks_by_index(x[q], run_records);
      x[q] = RecordSorter(SortOrder::by_key, run_records);
      if (all_finite[q]) {
        s.quantities[q].spearman[j] = pearson_of_ranks(rx, quantity_ranks[q]);
        continue;
      }
      // Some values of this parameter are not finite: the quantity ranked over the other rows.
      RecordSorter y(SortOrder::by_key, run_records);
      for_blocks(rows, counted_blocks, column, [&](int64_t, const RowBlock& b) {
        for (std::size_t k = 0; k < b.state.size(); ++k)
          if (counts(b, k, q) && std::isfinite(b.parameter[k])) y.push({quantity(b, k, q), y.size()});
      });
      y.finish();
      s.quantities[q].spearman[j] = pearson_of_ranks(rx, ranks_by_index(y, run_records));
    }
  }
  return s;
}

SummaryData summarize(const std::vector<SampleRow>& rows, std::size_t n_parameters, const std::vector<double>& levels) {
  return summarize(SampleRowsSource(rows, n_parameters), levels);
}

}  // namespace buckle::io
