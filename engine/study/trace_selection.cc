#include "engine/study/trace_selection.h"

#include <algorithm>
#include <cmath>

namespace buckle::study {

int traces_per_sample(const StudyDefinition& s) {
  if (s.evaluate.mode == EvaluateMode::eigen) return 0;
  const bool controlled = s.controller.kind != control::ControllerKind::none;
  return (s.evaluate.passive || !controlled ? 1 : 0) + (controlled ? 1 : 0);
}

namespace {

// The selection over n rows: ok(p) says whether row p may be chosen, F_max(p) / F_max_eigen(p)
// its values.
template <class Ok, class Fmax, class Feigen>
std::vector<int64_t> worst_of(size_t n, const Ok& ok, const Fmax& F_max, const Feigen& F_max_eigen, int count) {
  std::vector<int64_t> order;
  for (size_t p = 0; p < n; ++p)
    if (ok(p)) order.push_back(static_cast<int64_t>(p));
  auto key = [&](int64_t p) {
    const double f = F_max(static_cast<size_t>(p));
    return std::isfinite(f) ? f : F_max_eigen(static_cast<size_t>(p));
  };
  std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return key(a) < key(b); });
  order.resize(std::min<size_t>(order.size(), static_cast<size_t>(std::max(0, count))));
  return order;
}

}  // namespace

std::vector<int64_t> worst_rows(const io::SummaryColumns& rows, int count) {
  return worst_of(
      rows.rows(), [&](size_t p) { return rows.ok(p); }, [&](size_t p) { return rows.F_max_N(p); },
      [&](size_t p) { return rows.F_max_eigen_N(p); }, count);
}

std::vector<int64_t> worst_rows(const std::vector<io::SampleRow>& rows, int count) {
  return worst_of(
      rows.size(), [&](size_t p) { return rows[p].status == "ok"; }, [&](size_t p) { return rows[p].F_max_N; },
      [&](size_t p) { return rows[p].F_max_eigen_N; }, count);
}

}  // namespace buckle::study
