#pragma once
// The HDF5 results file: creates layout version kCurrentResultsVersion (results_schema/
// results.v2.json; readers' guide: results_schema/README.md), reads and resumes every readable
// version in its own version (layout_versions.h translates the values that differ). The
// records it reads and writes are in results_records.h.
//
// Crash safety without SWMR. create() builds the WHOLE layout under a temporary name in the
// target's directory (every group, dataset and attribute; datasets allocated early and filled
// with their fill value, chunked with Fletcher32 checksums where HDF5 can chunk them
// (chunked_storage.h); fixed-length strings only), closes it and renames it to
// `path`, so a half-created file never sits at `path`. After that the writer only overwrites
// data in place: raw data of the pre-allocated datasets, plus same-size rewrites of three
// fixed-size attributes (trace slot sample_index/kind/length, /optimization/history length).
// No object is created, extended or deleted after create(), so the file's structure never
// changes and a kill -9 at any moment leaves a readable file. (One exception: a kill in the
// middle of writing a chunk, inside the one write() call of its bytes, can leave that chunk
// half new and failing its checksum, which check_results() then reports; its committed rows
// are lost. A contiguous dataset, rewritten with the same bytes there, would keep them.)
//
// Commit protocol. write_row / write_trace / write_optimization_entry write data only. flush()
//   1. H5Fflush (all data written so far reaches the file),
//   2. sets /samples/completed = 1 for every row written since the last flush, and the trace
//      slots' and the optimization history's length attributes,
//   3. H5Fflush again.
// So a row counts (completed = 1) only after its data is in the file. Overwriting a completed
// row or a used trace slot first clears its flag / slot header and flushes, so a torn rewrite
// is never marked whole. Rows written but not flushed are lost on a crash (completed = 0);
// resume reopens with open_existing(path, true), reads completed() and rewrites the rest.
//
// Durability::process_crash (default) survives the writing process dying (kill -9, abort,
// OOM kill): flushed data is in the kernel's page cache. Durability::power_loss also fsync()s
// after each H5Fflush, so the order "data before flag" holds on disk too (slower: two fsyncs
// per flush).
//
// Not crash-safe: /summary, /optimization/best and /optimization/result are rewritten in place without a commit flag
// (after an unclean stop they may lag /samples; recompute from the completed rows).
//
// Threads: the HDF5 library as Debian builds it is not thread-safe. Exactly one thread owns a
// ResultsFile and makes every call on it, and no other thread of the process may use HDF5
// meanwhile (the batch runner has a single writer thread). Two processes must not open the
// same file for writing: HDF5's file lock refuses the second (an error naming the file).
//
// Errors: every failure throws ResultsFileError, whose message names the file (and the HDF5
// object where one is involved).

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/results_records.h"
#include "engine/io/row_source.h"

namespace buckle::io {

inline constexpr const char* kSchemaName = "buckle-results";

class ResultsFileError : public std::runtime_error {
 public:
  enum class Reason {
    exists,               // create() without force on an existing path ("use --force")
    in_use,               // create() with force on a file another process has open (its lock)
    cannot_create,        // directory missing / not writable, disk full during creation
    cannot_open,          // missing, not HDF5, locked by another writer, read-only
    not_results_file,     // an HDF5 file without schema_name = "buckle-results"
    unsupported_version,  // schema_version this buckle does not read
    damaged,              // a results file whose layout cannot be read (an object missing,
                          // mistyped or unreadable: check_results() says which)
    invalid_record,       // a record that does not fit the layout (sizes, enums, positions)
    io,                   // an HDF5 failure while reading or writing an open file
  };
  ResultsFileError(Reason reason, std::string path, const std::string& message)
      : std::runtime_error(message), reason_(reason), path_(std::move(path)) {}
  Reason reason() const { return reason_; }
  const std::string& path() const { return path_; }

 private:
  Reason reason_;
  std::string path_;
};

enum class Durability { process_crash, power_loss };

class ResultsFile {
 public:
  // Creates the file with the whole layout and writes root, /study_text and /nominal (and
  // /samples/index by layout.sample_index, quantile levels, names). Refuses an existing `path` unless `force`
  // (the existing file is then replaced atomically by rename, never truncated in place).
  // Validates the inputs first (sizes, enums, string lengths, shard K/N). Returns the file
  // open for writing. Everything is allocated and filled now, so the file has its final size
  // at once: about (461 + 8 n_parameters) bytes per sample row (352 of them the fixed strings,
  // 256 the message) + 112 bytes per trace row and slot, plus per chunk (chunked_storage.h) its
  // checksum, its share of the chunk index and the rest of its 4 KiB page (the message's
  // 15-row chunks leave 252 bytes); e.g. 1e5 samples, 4 parameters, 4 slots of 1e4 rows: about
  // 54 MB before the chunks. Measured: 1e5 rows of 14 parameters without traces (bench/
  // summary_memory create), 55,734,400 bytes contiguous, 59,314,720 chunked (+6.4 %).
  static ResultsFile create(const std::string& path, const FileLayout& layout, const RootInfo& root,
                            const NominalInfo& nominal, bool force);
  // Opens a results file for resume / merge (writable) or reading. Checks schema_name and
  // schema_version; the structure is trusted (run check_results() to validate it).
  static ResultsFile open_existing(const std::string& path, bool writable);

  ResultsFile(ResultsFile&&) noexcept;
  ResultsFile& operator=(ResultsFile&&) noexcept;  // flushes and closes the file it held
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;
  // Flushes (committing rows written since the last flush) and closes; errors are swallowed,
  // call close() to see them.
  ~ResultsFile();

  const std::string& path() const;
  bool writable() const;
  const RootInfo& root() const;
  // As stored, except sample_index, which is not read back (sample_indices() reads the rows').
  const FileLayout& layout() const;
  const NominalInfo& nominal() const;

  // These read the file each time: a ResultsFile keeps nothing per row in memory.
  std::vector<uint8_t> completed() const;      // [n_samples_in_file], 1 = committed
  std::vector<uint8_t> completed(int64_t first, int64_t count) const;  // rows [first, first + count)
  std::vector<int64_t> sample_indices() const; // /samples/index (-1 where unknown)
  // What /summary reads (row_source.h) of rows [first, first + count): committed rows by their
  // status, the others RowState::not_completed (also rows written since the last flush).
  void read_block(int64_t first, int64_t count, int parameter, RowBlock& block) const;
  // The same for a design's statistics (row_source.h, DesignBlock): state, /samples/index and the
  // number outputs `outputs` of rows [first, first + count); rows not completed: not_completed.
  void read_design_block(int64_t first, int64_t count, const std::vector<std::string>& outputs,
                         DesignBlock& block) const;

  // Writes row `position` (0-based row of this file); status must be "ok" or "error", the
  // index that of the row's sample (if /samples/index already has one for the row, the same).
  // Committed by the next flush().
  void write_row(int64_t position, const SampleRow& row);
  SampleRow read_row(int64_t position) const;
  // Rows [first, first + count) as stored, committed or not (completed() says which), one
  // read per dataset for the whole block; read_row(p) is read_rows(p, 1)[0].
  std::vector<SampleRow> read_rows(int64_t first, int64_t count) const;

  // Writes trace slot `slot`, keeping the first layout().trace_capacity rows. The slot's
  // sample_index, kind and length are set by the next flush().
  void write_trace(int slot, const TraceData& trace);
  TraceData read_trace(int slot) const;  // length rows (0 rows and sample_index -1 if unused)

  // Rewrites /summary (quantile levels must equal layout().quantile_levels).
  void write_summary(const SummaryData& summary);
  SummaryData read_summary() const;

  // /optimization (layout().optimization_capacity > 0 only). Entry k is committed by the next
  // flush(), which sets history length = 1 + the largest k written so far.
  void write_optimization_entry(int64_t k, const OptimizationEntry& entry);
  OptimizationEntry read_optimization_entry(int64_t k) const;
  int64_t optimization_length() const;
  void write_optimization_best(const OptimizationBest& best);
  OptimizationBest read_optimization_best() const;
  // /optimization/result: why the search ended (an entry of the schema's enum: NLopt's result
  // name, "interrupted"; "not_ended" until written). Written in place; the next flush makes it
  // durable.
  void write_optimization_result(const std::string& result);
  std::string read_optimization_result() const;

  // The commit protocol above. No-op on a read-only file.
  void flush(Durability durability = Durability::process_crash);
  // flush() and close; the object is unusable afterwards.
  void close();

 private:
  struct Impl;
  explicit ResultsFile(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The rows of a results file as a RowSource, committed ones only (ResultsFile::read_block).
class CommittedRows : public RowSource {
 public:
  explicit CommittedRows(const ResultsFile& file) : file_(file) {}
  int64_t rows() const override { return file_.layout().n_samples_in_file; }
  std::size_t n_parameters() const override { return file_.layout().parameter_names.size(); }
  void read(int64_t first, int64_t count, int parameter, RowBlock& block) const override {
    file_.read_block(first, count, parameter, block);
  }
  void read_design(int64_t first, int64_t count, const std::vector<std::string>& outputs,
                   DesignBlock& block) const override {
    file_.read_design_block(first, count, outputs, block);
  }

 private:
  const ResultsFile& file_;
};

// Cuts a message to at most `max_bytes` bytes at a UTF-8 character boundary, ending in "..."
// when cut (what write_row does with SampleRow::message).
std::string truncate_message(const std::string& message, std::size_t max_bytes = kMessageLength);

}  // namespace buckle::io
