#include "engine/io/nested_summary.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace buckle::io {

NestedSummary summarize_nested(const RowSource& rows, const std::vector<double>& levels, const DesignLayout& design,
                               DescribeValues describe) {
  const long long points = design.outer_points;
  if (design.kind != DesignKind::nested || points < 1 ||
      design.outer_values.size() != static_cast<std::size_t>(points) * design.n_outer_parameters)
    throw std::invalid_argument("summarize_nested: not a nested design of " + std::to_string(points) +
                                " outer points with their values");
  const std::size_t n_quantities = summarised_outputs().size();
  const auto n_points = static_cast<std::size_t>(points);
  NestedSummary s;
  s.n_outer_parameters = design.n_outer_parameters;
  s.outer_values = design.outer_values;
  s.n_error.assign(n_points, 0);
  std::vector<std::vector<std::vector<double>>> values(n_quantities, std::vector<std::vector<double>>(n_points));
  for_each_design_block(rows, summarised_outputs(), [&](int64_t, const DesignBlock& b) {
    for (std::size_t k = 0; k < b.state.size(); ++k) {
      if (b.state[k] == RowState::not_completed || b.index[k] < 0) continue;
      const auto o = static_cast<std::size_t>(b.index[k] % points);
      if (b.state[k] == RowState::error) ++s.n_error[o];
      if (b.state[k] != RowState::ok) continue;
      for (std::size_t q = 0; q < n_quantities; ++q)
        if (std::isfinite(b.values[q][k])) values[q][o].push_back(b.values[q][k]);
    }
  });
  for (std::size_t q = 0; q < n_quantities; ++q) {
    NestedQuantity nq{summarised_outputs()[q], {}};
    for (std::size_t o = 0; o < n_points; ++o) {
      nq.points.push_back(describe(values[q][o], levels));
      std::vector<double>().swap(values[q][o]);
    }
    s.quantities.push_back(std::move(nq));
  }
  return s;
}

}  // namespace buckle::io
