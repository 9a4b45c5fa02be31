#include "engine/study/trace_selection.h"

#include <algorithm>
#include <cmath>

namespace buckle::study {

int traces_per_sample(const StudyDefinition& s) {
  if (s.evaluate.mode == EvaluateMode::eigen) return 0;
  const bool controlled = s.controller.kind != control::ControllerKind::none;
  return (s.evaluate.passive || !controlled ? 1 : 0) + (controlled ? 1 : 0);
}

std::vector<int64_t> worst_rows(const io::SummaryColumns& rows, int count) {
  std::vector<int64_t> order;
  for (size_t p = 0; p < rows.rows(); ++p)
    if (rows.ok(p)) order.push_back(static_cast<int64_t>(p));
  auto key = [&](int64_t p) {
    const double f = rows.F_max_N(static_cast<size_t>(p));
    return std::isfinite(f) ? f : rows.F_max_eigen_N(static_cast<size_t>(p));
  };
  std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return key(a) < key(b); });
  order.resize(std::min<size_t>(order.size(), static_cast<size_t>(std::max(0, count))));
  return order;
}

std::vector<int64_t> worst_rows(const std::vector<io::SampleRow>& rows, int count) {
  io::SummaryColumns columns(rows.size(), rows.empty() ? 0 : rows.front().parameters.size());
  for (size_t p = 0; p < rows.size(); ++p) {
    io::SampleRow r = rows[p];
    r.parameters.resize(columns.n_parameters());  // only status and F_max are read here
    columns.set(p, r);
  }
  return worst_rows(columns, count);
}

}  // namespace buckle::study
