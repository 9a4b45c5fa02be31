#include "engine/runner/row_ranges.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace buckle::study {

void RowRanges::append(int64_t begin, int64_t end) {
  if (begin >= end || (!end_.empty() && begin < end_.back()))
    throw std::invalid_argument("RowRanges::append: [" + std::to_string(begin) + ", " + std::to_string(end) +
                                ") is empty or not after the last range");
  if (!end_.empty() && begin == end_.back()) {
    end_.back() = end;
  } else {
    begin_.push_back(begin);
    end_.push_back(end);
    before_.push_back(size_);
  }
  size_ += end - begin;
}

int64_t RowRanges::at(int64_t j) const {
  if (j < 0 || j >= size_)
    throw std::out_of_range("RowRanges::at(" + std::to_string(j) + ") of " + std::to_string(size_) + " positions");
  const auto r = static_cast<std::size_t>(std::upper_bound(before_.begin(), before_.end(), j) - before_.begin()) - 1;
  return begin_[r] + (j - before_[r]);
}

}  // namespace buckle::study
