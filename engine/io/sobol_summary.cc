#include "engine/io/sobol_summary.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/io/sobol_indices.h"

namespace buckle::io {

SobolData sobol_summary(const RowSource& rows, const DesignLayout& design) {
  if (design.kind != DesignKind::saltelli) throw std::invalid_argument("sobol_summary: not a Saltelli design");
  for (const std::string& q : design.quantities)
    if (q != "F_max_N" && q != "F_max_eigen_N" && q != "F_adm_passive_N")
      throw std::invalid_argument("sobol_summary: no Sobol indices of '" + q + "'");
  const std::size_t P = design.n_parameters;
  const int64_t width = static_cast<int64_t>(P) + 2;
  const int64_t groups = design.groups, plan_rows = groups * width;
  const std::size_t nq = design.quantities.size();
  const auto size = static_cast<std::size_t>(plan_rows);
  std::vector<std::vector<double>> f(nq, std::vector<double>(size, kNotEvaluated));
  std::vector<uint8_t> completed(size, 0);
  for_each_design_block(rows, design.quantities, [&](int64_t, const DesignBlock& b) {
    for (std::size_t k = 0; k < b.state.size(); ++k) {
      const int64_t i = b.index[k];
      if (b.state[k] == RowState::not_completed || i < 0 || i >= plan_rows) continue;
      completed[static_cast<std::size_t>(i)] = 1;
      if (b.state[k] != RowState::ok) continue;
      for (std::size_t q = 0; q < nq; ++q) f[q][static_cast<std::size_t>(i)] = b.values[q][k];
    }
  });
  std::vector<uint8_t> complete(static_cast<std::size_t>(groups), 1);
  for (int64_t g = 0; g < groups; ++g)
    for (int64_t r = 0; r < width; ++r)
      if (!completed[static_cast<std::size_t>(g * width + r)]) complete[static_cast<std::size_t>(g)] = 0;

  SobolData d;
  d.base_size = groups;
  d.bootstrap = design.bootstrap;
  for (std::size_t q = 0; q < nq; ++q) {
    SobolQuantity sq;
    sq.name = design.quantities[q];
    std::vector<double> f_A, f_B;
    std::vector<std::vector<double>> f_AB(P);
    for (int64_t g = 0; g < groups; ++g) {
      if (!complete[static_cast<std::size_t>(g)]) continue;
      const double* v = &f[q][static_cast<std::size_t>(g * width)];
      bool all_finite = true;
      for (int64_t r = 0; r < width; ++r) all_finite = all_finite && std::isfinite(v[r]);
      if (!all_finite) {
        ++sq.groups_dropped;
        continue;
      }
      ++sq.groups_used;
      f_A.push_back(v[0]);
      f_B.push_back(v[1]);
      for (std::size_t j = 0; j < P; ++j) f_AB[j].push_back(v[2 + j]);
    }
    const SobolIntervals e = sobol_indices_with_intervals(f_A, f_B, f_AB, design.bootstrap, design.seed);
    sq.first_order = e.estimate.first_order;
    sq.total = e.estimate.total;
    sq.first_order_ci = e.first_order_ci;
    sq.total_ci = e.total_ci;
    d.quantities.push_back(std::move(sq));
  }
  return d;
}

}  // namespace buckle::io
