#include "engine/cli/run_headline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace buckle::cli {
namespace {

std::string format(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::string name_of(const std::vector<std::string>& names, std::size_t j) {
  return j < names.size() ? names[j] : "parameter " + std::to_string(j);
}

// Positions 0 .. n-1 ordered by `key` descending (NaN last), ties in column order.
std::vector<std::size_t> ranked(const std::vector<double>& key) {
  std::vector<std::size_t> order(key.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool fa = std::isfinite(key[a]), fb = std::isfinite(key[b]);
    if (fa != fb) return fa;
    return fa && key[a] > key[b];
  });
  return order;
}

std::string interval(const std::array<double, 2>& ci, const char* f) {
  if (!std::isfinite(ci[0]) || !std::isfinite(ci[1])) return "";
  return " [" + format(f, ci[0]) + ", " + format(f, ci[1]) + "]";
}

void statistics_lines(const io::SummaryData& s, std::string& out) {
  for (const char* name : {"F_max_N", "F_max_eigen_N"}) {
    const io::QuantityStats& q = s.at(name).stats;
    if (q.count == 0) continue;
    out += std::string(name) + ": " + std::to_string(q.count) + " values" + format(", mean %.1f N", q.mean);
    for (std::size_t k = 0; k < q.quantiles.size(); ++k)
      out += format(", %g %%", 100 * q.quantile_levels[k]) + format(" %.1f N", q.quantiles[k]);
    out += "\n";
  }
}

void sobol_lines(const io::SobolData& d, const std::vector<std::string>& names, std::string& out) {
  for (const io::SobolQuantity& q : d.quantities) {
    if (q.groups_used == 0) continue;
    out += "Sobol indices of " + q.name + " (" + std::to_string(q.groups_used) + " of " + std::to_string(d.base_size) +
           " groups used, " + std::to_string(q.groups_dropped) + " dropped), by total index:\n";
    const std::vector<std::size_t> order = ranked(q.total);
    for (std::size_t r = 0; r < std::min(order.size(), kHeadlineParameters); ++r) {
      const std::size_t j = order[r];
      out += "  " + name_of(names, j) + ": ST " + format("%.3f", q.total[j]) + interval(q.total_ci[j], "%.3f") +
             ", S " + format("%.3f", q.first_order[j]) + interval(q.first_order_ci[j], "%.3f") + "\n";
    }
  }
}

void morris_lines(const io::MorrisSummary& m, const std::vector<std::string>& names, std::string& out) {
  for (const io::MorrisQuantity& q : m.quantities) {
    if (std::none_of(q.count.begin(), q.count.end(), [](int64_t c) { return c > 0; })) continue;
    out += "Morris screening of " + q.name + " (" + std::to_string(m.trajectories) + " trajectories, " +
           std::to_string(m.levels) + " levels), by mu* [per unit level]:\n";
    const std::vector<std::size_t> order = ranked(q.mu_star);
    for (std::size_t r = 0; r < std::min(order.size(), kHeadlineParameters); ++r) {
      const std::size_t j = order[r];
      out += "  " + name_of(names, j) + ": mu* " + format("%.4g", q.mu_star[j]) + interval(q.mu_star_ci[j], "%.4g") +
             ", sigma " + format("%.4g", q.sigma[j]) + ", " + std::to_string(q.count[j]) + " effects\n";
    }
  }
}

void nested_lines(const io::NestedSummary& n, const std::vector<std::string>& names, std::string& out) {
  for (const io::NestedQuantity& q : n.quantities) {
    if (std::none_of(q.points.begin(), q.points.end(), [](const io::QuantityStats& p) { return p.count > 0; }))
      continue;
    out += q.name + " per outer point:\n";
    for (std::size_t o = 0; o < q.points.size(); ++o) {
      const io::QuantityStats& p = q.points[o];
      std::string at;
      for (std::size_t j = 0; j < n.n_outer_parameters; ++j)
        at += (j ? ", " : "") + name_of(names, j) + " = " + format("%g", n.outer_values[o * n.n_outer_parameters + j]);
      out += "  " + at + ": " + std::to_string(p.count) + " values";
      if (p.count > 0) {
        out += format(", mean %.1f N", p.mean);
        if (!p.quantiles.empty())
          out += format(", %g %%", 100 * p.quantile_levels.front()) + format(" %.1f N", p.quantiles.front());
      }
      out += "\n";
    }
  }
}

void copula_lines(const io::CopulaSummary& c, const std::vector<std::string>& names, std::string& out) {
  const std::size_t k = c.layout.columns.size();
  out += "copula over " + std::to_string(c.n) + " rows, rank correlation realised (requested):\n";
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b)
      out += "  " + name_of(names, c.layout.columns[a]) + " with " + name_of(names, c.layout.columns[b]) + ": " +
             format("%.3f", c.realised_rank_correlation[a * k + b]) + " (" +
             format("%.3f", c.layout.rank_correlation[a * k + b]) + ")\n";
}

}  // namespace

std::string run_headline(const io::SummaryData& s, const std::vector<std::string>& names) {
  std::string out;
  statistics_lines(s, out);
  if (s.sobol) sobol_lines(*s.sobol, names, out);
  if (s.morris) morris_lines(*s.morris, names, out);
  if (s.nested) nested_lines(*s.nested, names, out);
  if (s.copula) copula_lines(*s.copula, names, out);
  return out;
}

}  // namespace buckle::cli
