#pragma once
// The rows that /summary and the trace selection "worst" read, a block at a time: from a
// results file (ResultsFile's CommittedRows, results_file.h) or from a list of SampleRows.
// Reading blocks instead of keeping a copy of every row is what keeps a writer's memory
// independent of the sample count.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/results_records.h"

namespace buckle::io {

enum class RowState : uint8_t { not_completed, ok, error, other };

// Columns of rows [first, first + count) of a source.
struct RowBlock {
  std::vector<RowState> state;
  std::vector<std::vector<double>> values;  // [q][row]: the summarised outputs, summarised_outputs() order
  std::vector<double> parameter;  // the column asked for; empty when none was
  // The column of summarised output `name` (throws std::out_of_range for another name).
  const std::vector<double>& column(std::string_view name) const { return values.at(summarised_position(name)); }
};

// Rows [first, first + count) as a design's statistics read them (sobol_summary.h,
// morris_effects.h, nested_summary.h): the state, the plan index (/samples/index; -1 where not
// set) and the number outputs asked for by name, [output][row]. The plain /summary reads
// RowBlocks, without the index.
struct DesignBlock {
  std::vector<RowState> state;
  std::vector<int64_t> index;
  std::vector<std::vector<double>> values;
};

class RowSource {
 public:
  virtual ~RowSource() = default;
  virtual int64_t rows() const = 0;
  virtual std::size_t n_parameters() const = 0;
  // Fills `block` (resized to count) for rows [first, first + count), 0 <= first,
  // first + count <= rows(); with parameter j (0 <= j < n_parameters()) also that column, with
  // parameter = kNoParameter not.
  static constexpr int kNoParameter = -1;
  virtual void read(int64_t first, int64_t count, int parameter, RowBlock& block) const = 0;
  // Fills `block` for rows [first, first + count) with the number outputs `outputs`
  // (sample_outputs.h dataset names). The default throws std::logic_error: a source without
  // plan indices cannot serve a design's statistics.
  virtual void read_design(int64_t first, int64_t count, const std::vector<std::string>& outputs,
                           DesignBlock& block) const;
};

// Calls f(first, block) for consecutive blocks of at most kBlockRows rows, in row order.
inline constexpr int64_t kBlockRows = 2048;
template <class F>
void for_each_block(const RowSource& source, int parameter, F&& f) {
  RowBlock block;
  for (int64_t first = 0; first < source.rows(); first += kBlockRows) {
    const int64_t count = std::min<int64_t>(kBlockRows, source.rows() - first);
    source.read(first, count, parameter, block);
    f(first, static_cast<const RowBlock&>(block));
  }
}

// The same for DesignBlocks of the number outputs `outputs`.
template <class F>
void for_each_design_block(const RowSource& source, const std::vector<std::string>& outputs, F&& f) {
  DesignBlock block;
  for (int64_t first = 0; first < source.rows(); first += kBlockRows) {
    const int64_t count = std::min<int64_t>(kBlockRows, source.rows() - first);
    source.read_design(first, count, outputs, block);
    f(first, static_cast<const DesignBlock&>(block));
  }
}

// A list of rows, all of them completed. Throws std::invalid_argument if a row has a parameter
// count other than n_parameters.
class SampleRowsSource : public RowSource {
 public:
  SampleRowsSource(const std::vector<SampleRow>& rows, std::size_t n_parameters);
  int64_t rows() const override { return static_cast<int64_t>(rows_.size()); }
  std::size_t n_parameters() const override { return n_parameters_; }
  void read(int64_t first, int64_t count, int parameter, RowBlock& block) const override;
  void read_design(int64_t first, int64_t count, const std::vector<std::string>& outputs,
                   DesignBlock& block) const override;

 private:
  const std::vector<SampleRow>& rows_;
  std::size_t n_parameters_;
};

// "ok" / "error" / other as a RowState; a fixed-length field counts up to its first NUL.
RowState state_of_status(std::string_view status);

}  // namespace buckle::io
