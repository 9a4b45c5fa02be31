#include "engine/study/trace_selection.h"

#include <algorithm>
#include <cmath>

namespace buckle::study {

int traces_per_sample(const StudyDefinition& s) {
  if (s.evaluate.mode == EvaluateMode::eigen) return 0;
  const bool controlled = s.controller.kind != control::ControllerKind::none;
  return (s.evaluate.passive || !controlled ? 1 : 0) + (controlled ? 1 : 0);
}

std::vector<int64_t> worst_rows(const std::vector<io::SampleRow>& rows, int count) {
  std::vector<int64_t> order;
  for (size_t p = 0; p < rows.size(); ++p)
    if (rows[p].status == "ok") order.push_back(static_cast<int64_t>(p));
  auto key = [&](int64_t p) {
    const double f = rows[static_cast<size_t>(p)].F_max_N;
    return std::isfinite(f) ? f : rows[static_cast<size_t>(p)].F_max_eigen_N;
  };
  std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return key(a) < key(b); });
  order.resize(std::min<size_t>(order.size(), static_cast<size_t>(std::max(0, count))));
  return order;
}

}  // namespace buckle::study
