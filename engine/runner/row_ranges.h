#pragma once
// A set of row positions as ascending, disjoint ranges [begin, end): the rows a run still has
// to compute. A fresh run is one range and a resumed one has a range per gap in its completed
// rows, so the set takes memory by its gaps, not by its rows. at(j) is the j-th position in
// ascending order, O(log ranges).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace buckle::study {

class RowRanges {
 public:
  // Appends [begin, end) (begin < end, begin >= the end of the last range; std::invalid_argument
  // otherwise); joins it to the last range when they touch.
  void append(int64_t begin, int64_t end);
  void append(int64_t position) { append(position, position + 1); }

  int64_t size() const { return size_; }
  std::size_t ranges() const { return begin_.size(); }
  // The j-th position, 0 <= j < size() (std::out_of_range otherwise).
  int64_t at(int64_t j) const;

 private:
  std::vector<int64_t> begin_, end_, before_;  // before_[r] = positions in ranges 0 .. r-1
  int64_t size_ = 0;
};

}  // namespace buckle::study
