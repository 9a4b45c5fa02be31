#pragma once
// Sorting more records than a writer should hold: a bounded-memory external merge sort, for the
// order statistics and ranks of /summary (summary.h), so that a study's memory does not grow
// with its sample count.
//
// A record is a (key, index) pair. SortOrder::by_key sorts by key, ties by index (a total order,
// since the callers' indices are unique); SortOrder::by_index sorts by index. Keys are compared
// with <, so they must not be NaN (-0.0 and 0.0 are equal keys, ordered by index).
//
// Memory. At most `run_records` records are buffered. Fewer records than that are sorted in
// memory and nothing touches the disk. Beyond, each full buffer is sorted and appended as a run
// to an unlinked temporary file in std::filesystem::temp_directory_path() ($TMPDIR, else /tmp);
// finish() then merges the runs kFanIn at a time into longer runs until at most kFanIn remain.
// A Cursor merges those with one read buffer of run_records / runs records per run. So a
// sorter holds about run_records records (16 bytes each), and each open cursor as many again,
// whatever the count n. The file takes 16 n bytes per level: the runs, then each merge pass;
// ceil(log_kFanIn(runs)) levels for runs = ceil(n / run_records), so at the default size one
// level up to 2^18 records and two up to 2^24. What grows with n is the list of runs before
// finish() merges them: 16 bytes per run_records records.
//
// Errors (the temporary file cannot be created or written: disk full, TMPDIR missing) throw
// std::runtime_error naming the directory.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace buckle::io {

struct KeyedIndex {
  double key = 0;
  int64_t index = 0;
};

enum class SortOrder { by_key, by_index };

class RecordSorter {
 public:
  static constexpr std::size_t kDefaultRunRecords = 4096;  // 64 KB
  static constexpr std::size_t kFanIn = 64;

  explicit RecordSorter(SortOrder order, std::size_t run_records = kDefaultRunRecords);
  ~RecordSorter();
  RecordSorter(RecordSorter&&) noexcept;
  RecordSorter& operator=(RecordSorter&&) noexcept;
  RecordSorter(const RecordSorter&) = delete;
  RecordSorter& operator=(const RecordSorter&) = delete;

  // Before finish() only (std::logic_error otherwise).
  void push(const KeyedIndex& record);
  // Sorts what is buffered and merges runs down to at most kFanIn. Once only.
  void finish();

  int64_t size() const { return size_; }
  // Whether runs went to the temporary file (n >= run_records).
  bool spilled() const;
  // Merge levels written to the file (0 in memory); for tests.
  int merge_levels() const;

  // The records in order. Cursors are independent: several may be open at once, each reading
  // the sorter from its start. Valid while the sorter lives. After finish() only.
  class Cursor {
   public:
    Cursor(Cursor&&) noexcept;
    Cursor& operator=(Cursor&&) noexcept;
    ~Cursor();
    bool valid() const;              // false once every record has been passed
    const KeyedIndex& get() const;   // the current record (valid() only)
    void next();

   private:
    friend class RecordSorter;
    struct Impl;
    explicit Cursor(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
  };
  Cursor cursor() const;

 private:
  struct Spill;
  SortOrder order_;
  std::size_t run_records_;
  int64_t size_ = 0;
  bool finished_ = false;
  std::vector<KeyedIndex> buffer_;
  std::unique_ptr<Spill> spill_;  // null while everything is in memory
};

}  // namespace buckle::io
