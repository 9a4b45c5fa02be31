#include "python/summary_dict.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <vector>

namespace py = pybind11;

namespace buckle::python {
namespace {

template <class T>
py::array_t<T> array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// rows x cols from a row-major vector.
py::array_t<double> matrix(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(rows * cols), a.mutable_data());
  return a;
}

py::array_t<double> pairs(const std::vector<std::array<double, 2>>& v) {
  std::vector<double> flat;
  for (const auto& p : v) flat.insert(flat.end(), {p[0], p[1]});
  return matrix(flat, v.size(), 2);
}

py::dict statistics(const io::QuantityStats& q) {
  py::dict s;
  s["count"] = q.count;
  s["mean"] = q.mean;
  s["std"] = q.std;
  s["min"] = q.min;
  s["max"] = q.max;
  s["quantile_levels"] = array(q.quantile_levels);
  s["quantiles"] = array(q.quantiles);
  return s;
}

py::dict sobol(const io::SobolData& d) {
  py::dict g;
  g["base_size"] = d.base_size;
  g["bootstrap"] = d.bootstrap;
  for (const io::SobolQuantity& q : d.quantities) {
    py::dict s;
    s["first_order"] = array(q.first_order);
    s["total"] = array(q.total);
    s["first_order_ci"] = pairs(q.first_order_ci);
    s["total_ci"] = pairs(q.total_ci);
    s["groups_used"] = q.groups_used;
    s["groups_dropped"] = q.groups_dropped;
    g[py::str(q.name)] = s;
  }
  return g;
}

py::dict morris(const io::MorrisSummary& m) {
  py::dict g;
  g["levels"] = m.levels;
  g["trajectories"] = m.trajectories;
  g["bootstrap"] = m.bootstrap;
  for (const io::MorrisQuantity& q : m.quantities) {
    py::dict s;
    s["mu"] = array(q.mu);
    s["mu_star"] = array(q.mu_star);
    s["sigma"] = array(q.sigma);
    s["count"] = array(q.count);
    s["mu_star_ci"] = pairs(q.mu_star_ci);
    g[py::str(q.name)] = s;
  }
  return g;
}

py::dict nested(const io::NestedSummary& n) {
  py::dict g;
  g["outer_values"] = matrix(n.outer_values, n.points(), n.n_outer_parameters);
  g["n_error"] = array(n.n_error);
  for (const io::NestedQuantity& q : n.quantities) {
    std::vector<int64_t> count;
    std::vector<double> mean, std, min, max, quantiles;
    const std::size_t levels = q.points.empty() ? 0 : q.points.front().quantiles.size();
    for (const io::QuantityStats& p : q.points) {
      count.push_back(p.count);
      mean.push_back(p.mean);
      std.push_back(p.std);
      min.push_back(p.min);
      max.push_back(p.max);
      quantiles.insert(quantiles.end(), p.quantiles.begin(), p.quantiles.end());
    }
    py::dict s;
    s["count"] = array(count);
    s["mean"] = array(mean);
    s["std"] = array(std);
    s["min"] = array(min);
    s["max"] = array(max);
    s["quantiles"] = matrix(quantiles, q.points.size(), levels);
    g[py::str(q.name)] = s;
  }
  return g;
}

py::dict copula(const io::CopulaSummary& c) {
  const std::size_t k = c.layout.columns.size();
  std::vector<int64_t> columns(c.layout.columns.begin(), c.layout.columns.end());
  py::dict g;
  g["columns"] = array(columns);
  g["rank_correlation"] = matrix(c.layout.rank_correlation, k, k);
  g["normal_correlation"] = matrix(c.layout.normal_correlation, k, k);
  g["realised_rank_correlation"] = matrix(c.realised_rank_correlation, k, k);
  g["realised_n"] = c.n;
  return g;
}

}  // namespace

py::dict summary_dict(const io::SummaryData& summary) {
  py::dict sum;
  sum["n_completed"] = summary.n_completed;
  sum["n_ok"] = summary.n_ok;
  sum["n_error"] = summary.n_error;
  for (const io::SummarisedQuantity& q : summary.quantities) {
    py::dict s = statistics(q.stats);
    s["spearman"] = array(q.spearman);
    s["spearman_n"] = array(q.spearman_n);
    std::vector<std::array<double, 2>> ci;
    for (const io::SpearmanInterval& i : q.spearman_ci) ci.push_back({i.low, i.high});
    s["spearman_ci"] = pairs(ci);
    sum[py::str(q.name)] = s;
  }
  if (summary.sobol) sum["sobol"] = sobol(*summary.sobol);
  if (summary.morris) sum["morris"] = morris(*summary.morris);
  if (summary.nested) sum["nested"] = nested(*summary.nested);
  if (summary.copula) sum["copula"] = copula(*summary.copula);
  return sum;
}

}  // namespace buckle::python
