#include "engine/runner/trace_selection.h"

#include "engine/control/controller_kinds.h"
#include <algorithm>
#include <cmath>
#include <utility>

namespace buckle::study {

int traces_per_sample(const StudyDefinition& s) {
  if (s.evaluate.mode == EvaluateMode::eigen) return 0;
  const bool controlled = control::has_controller(s.controller);
  return (s.evaluate.passive || !controlled ? 1 : 0) + (controlled ? 1 : 0);
}

std::vector<int64_t> worst_rows(const io::RowSource& rows, int count) {
  if (count <= 0) return {};
  const auto keep = static_cast<std::size_t>(count);
  // (key, position), ordered by key with NaN after every number, then by position; `worst`
  // is a max-heap of the `keep` smallest seen so far.
  using Entry = std::pair<double, int64_t>;
  auto before = [](const Entry& a, const Entry& b) {
    const bool na = std::isnan(a.first), nb = std::isnan(b.first);
    if (na != nb) return nb;
    if (!na && a.first != b.first) return a.first < b.first;
    return a.second < b.second;
  };
  std::vector<Entry> worst;
  io::for_each_block(rows, io::RowSource::kNoParameter, [&](int64_t first, const io::RowBlock& b) {
    const std::vector<double>& ramp = b.column("F_max_N");
    const std::vector<double>& eigen = b.column("F_max_eigen_N");
    for (std::size_t k = 0; k < b.state.size(); ++k) {
      if (b.state[k] != io::RowState::ok) continue;
      const Entry e{std::isfinite(ramp[k]) ? ramp[k] : eigen[k], first + static_cast<int64_t>(k)};
      if (worst.size() < keep) {
        worst.push_back(e);
        std::push_heap(worst.begin(), worst.end(), before);
      } else if (before(e, worst.front())) {
        std::pop_heap(worst.begin(), worst.end(), before);
        worst.back() = e;
        std::push_heap(worst.begin(), worst.end(), before);
      }
    }
  });
  std::sort_heap(worst.begin(), worst.end(), before);
  std::vector<int64_t> order;
  for (const Entry& e : worst) order.push_back(e.second);
  return order;
}

std::vector<int64_t> worst_rows(const std::vector<io::SampleRow>& rows, int count) {
  return worst_rows(io::SampleRowsSource(rows, rows.empty() ? 0 : rows.front().parameters.size()), count);
}

}  // namespace buckle::study
