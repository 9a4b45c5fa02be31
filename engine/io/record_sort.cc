#include "engine/io/record_sort.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace buckle::io {
namespace {

bool less(SortOrder order, const KeyedIndex& a, const KeyedIndex& b) {
  if (order == SortOrder::by_index) return a.index < b.index;
  if (a.key < b.key) return true;
  if (b.key < a.key) return false;
  return a.index < b.index;
}

void sort_records(SortOrder order, std::vector<KeyedIndex>& v) {
  std::sort(v.begin(), v.end(), [order](const KeyedIndex& a, const KeyedIndex& b) { return less(order, a, b); });
}

struct Run {
  int64_t first = 0;  // in records from the start of the file
  int64_t count = 0;
};

// An unlinked temporary file of records.
class TempFile {
 public:
  TempFile() {
    std::error_code ec;
    directory_ = std::filesystem::temp_directory_path(ec).string();
    if (ec) throw std::runtime_error("summary sort: no temporary directory: " + ec.message());
    // mkstemp's template: it replaces the six X with a unique name and creates the file.
    std::string name = (std::filesystem::path(directory_) / "buckle-sort-XXXXXX").string();
    fd_ = mkstemp(name.data());
    if (fd_ < 0)
      throw std::runtime_error("summary sort: cannot create a temporary file in '" + directory_ +
                               "': " + std::strerror(errno) + " (set TMPDIR to a writable directory)");
    unlink(name.c_str());
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  int fd() const { return fd_; }
  int64_t records() const { return records_; }

  void append(const KeyedIndex* data, std::size_t count) {
    const auto* bytes = reinterpret_cast<const char*>(data);
    std::size_t left = count * sizeof(KeyedIndex);
    off_t offset = static_cast<off_t>(records_ * static_cast<int64_t>(sizeof(KeyedIndex)));
    while (left > 0) {
      const ssize_t n = pwrite(fd_, bytes, left, offset);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw std::runtime_error("summary sort: cannot write the temporary file in '" + directory_ +
                                 "': " + std::strerror(n < 0 ? errno : ENOSPC) + " (set TMPDIR elsewhere)");
      bytes += n;
      left -= static_cast<std::size_t>(n);
      offset += n;
    }
    records_ += static_cast<int64_t>(count);
  }

 private:
  std::string directory_;
  int fd_ = -1;
  int64_t records_ = 0;
};

void read_records(int fd, int64_t first, std::size_t count, KeyedIndex* out) {
  auto* bytes = reinterpret_cast<char*>(out);
  std::size_t left = count * sizeof(KeyedIndex);
  off_t offset = static_cast<off_t>(first * static_cast<int64_t>(sizeof(KeyedIndex)));
  while (left > 0) {
    const ssize_t n = pread(fd, bytes, left, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("summary sort: cannot read the temporary file: ") +
                                         (n < 0 ? std::strerror(errno) : "unexpected end"));
    bytes += n;
    left -= static_cast<std::size_t>(n);
    offset += n;
  }
}

}  // namespace

struct RecordSorter::Spill {
  std::unique_ptr<TempFile> file = std::make_unique<TempFile>();
  std::vector<Run> runs;
  int levels = 1;

  // Appends sorted records as one run.
  void append_run(const std::vector<KeyedIndex>& sorted) {
    runs.push_back({file->records(), static_cast<int64_t>(sorted.size())});
    file->append(sorted.data(), sorted.size());
  }
};

// In memory: a view of the sorted buffer. Spilled: a k-way merge of runs, each read through
// its own buffer; `heap` holds the sources that have records left, the smallest on top.
struct RecordSorter::Cursor::Impl {
  SortOrder order = SortOrder::by_key;
  bool in_memory = false;
  const KeyedIndex* memory = nullptr;
  std::size_t memory_size = 0, memory_pos = 0;

  struct Source {
    int64_t next = 0, end = 0;  // records still in the file: [next, end)
    std::vector<KeyedIndex> buffer;
    std::size_t pos = 0;
    const KeyedIndex& current() const { return buffer[pos]; }
  };
  int fd = -1;
  std::size_t buffer_records = 1;
  std::vector<Source> sources;
  std::vector<int> heap;

  // Min-heap by the sources' current records (std heap functions keep the largest on top).
  bool heap_less(int a, int b) const { return less(order, sources[b].current(), sources[a].current()); }

  bool refill(Source& s) {
    const auto n =
        static_cast<std::size_t>(std::min<int64_t>(s.end - s.next, static_cast<int64_t>(buffer_records)));
    if (n == 0) return false;
    s.buffer.resize(n);
    read_records(fd, s.next, n, s.buffer.data());
    s.next += static_cast<int64_t>(n);
    s.pos = 0;
    return true;
  }

  void open(const std::vector<Run>& runs, std::size_t total_buffer) {
    buffer_records = std::max<std::size_t>(1, total_buffer / std::max<std::size_t>(1, runs.size()));
    sources.resize(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) {
      sources[k].next = runs[k].first;
      sources[k].end = runs[k].first + runs[k].count;
      if (refill(sources[k])) heap.push_back(static_cast<int>(k));
    }
    auto cmp = [this](int a, int b) { return heap_less(a, b); };
    std::make_heap(heap.begin(), heap.end(), cmp);
  }

  bool valid() const { return in_memory ? memory_pos < memory_size : !heap.empty(); }
  const KeyedIndex& get() const { return in_memory ? memory[memory_pos] : sources[heap.front()].current(); }
  void next() {
    if (in_memory) {
      ++memory_pos;
      return;
    }
    auto cmp = [this](int a, int b) { return heap_less(a, b); };
    std::pop_heap(heap.begin(), heap.end(), cmp);
    Source& s = sources[heap.back()];
    if (++s.pos < s.buffer.size() || refill(s))
      std::push_heap(heap.begin(), heap.end(), cmp);
    else
      heap.pop_back();
  }
};

RecordSorter::Cursor::Cursor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RecordSorter::Cursor::Cursor(Cursor&&) noexcept = default;
RecordSorter::Cursor& RecordSorter::Cursor::operator=(Cursor&&) noexcept = default;
RecordSorter::Cursor::~Cursor() = default;
bool RecordSorter::Cursor::valid() const { return impl_->valid(); }
const KeyedIndex& RecordSorter::Cursor::get() const { return impl_->get(); }
void RecordSorter::Cursor::next() { impl_->next(); }

RecordSorter::RecordSorter(SortOrder order, std::size_t run_records)
    : order_(order), run_records_(std::max<std::size_t>(2, run_records)) {}
RecordSorter::~RecordSorter() = default;
RecordSorter::RecordSorter(RecordSorter&&) noexcept = default;
RecordSorter& RecordSorter::operator=(RecordSorter&&) noexcept = default;

bool RecordSorter::spilled() const { return spill_ != nullptr; }
int RecordSorter::merge_levels() const { return spill_ ? spill_->levels : 0; }

void RecordSorter::push(const KeyedIndex& r) {
  if (finished_) throw std::logic_error("RecordSorter::push after finish()");
  buffer_.push_back(r);
  ++size_;
  if (buffer_.size() < run_records_) return;
  if (!spill_) spill_ = std::make_unique<Spill>();
  sort_records(order_, buffer_);
  spill_->append_run(buffer_);
  buffer_.clear();
}

void RecordSorter::finish() {
  if (finished_) throw std::logic_error("RecordSorter::finish called twice");
  finished_ = true;
  sort_records(order_, buffer_);
  if (!spill_) return;
  if (!buffer_.empty()) spill_->append_run(buffer_);
  std::vector<KeyedIndex>().swap(buffer_);
  // Merge passes: groups of kFanIn runs into one run of a new file, until at most kFanIn are left.
  while (spill_->runs.size() > kFanIn) {
    auto merged = std::make_unique<TempFile>();
    std::vector<Run> runs;
    std::vector<KeyedIndex> out;
    out.reserve(run_records_);
    for (std::size_t g = 0; g < spill_->runs.size(); g += kFanIn) {
      const std::size_t end = std::min(g + kFanIn, spill_->runs.size());
      const std::vector<Run> group(spill_->runs.begin() + static_cast<std::ptrdiff_t>(g),
                                   spill_->runs.begin() + static_cast<std::ptrdiff_t>(end));
      Cursor::Impl c;
      c.order = order_;
      c.fd = spill_->file->fd();
      c.open(group, run_records_);
      Run run{merged->records(), 0};
      for (; c.valid(); c.next()) {
        out.push_back(c.get());
        if (out.size() == run_records_) {
          merged->append(out.data(), out.size());
          out.clear();
        }
      }
      if (!out.empty()) merged->append(out.data(), out.size());
      out.clear();
      run.count = merged->records() - run.first;
      runs.push_back(run);
    }
    spill_->file = std::move(merged);
    spill_->runs = std::move(runs);
    ++spill_->levels;
  }
}

RecordSorter::Cursor RecordSorter::cursor() const {
  if (!finished_) throw std::logic_error("RecordSorter::cursor before finish()");
  auto impl = std::make_unique<Cursor::Impl>();
  impl->order = order_;
  if (!spill_) {
    impl->in_memory = true;
    impl->memory = buffer_.data();
    impl->memory_size = buffer_.size();
  } else {
    impl->fd = spill_->file->fd();
    impl->open(spill_->runs, run_records_);
  }
  return Cursor(std::move(impl));
}

}  // namespace buckle::io
