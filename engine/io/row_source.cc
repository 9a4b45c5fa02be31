#include "engine/io/row_source.h"

#include <stdexcept>
#include <string>

namespace buckle::io {
namespace {

// Copies row k's summarised outputs into their columns, in list order.
struct SummarisedValues {
  RowBlock& b;
  std::size_t k;
  std::size_t q = 0;
  void number(const OutputInfo& o, double v) {
    if (o.summary == Summary::statistics) b.values[q++][k] = v;
  }
  void integer(const OutputInfo&, int) {}
  void choice(const OutputInfo&, const std::string&, ChoiceValues) {}
};

// The number output `name` of a row.
struct NumberByName {
  const std::string& name;
  double value = kNotEvaluated;
  bool found = false;
  void number(const OutputInfo& o, double v) {
    if (o.name == name) value = v, found = true;
  }
  void integer(const OutputInfo&, int) {}
  void choice(const OutputInfo&, const std::string&, ChoiceValues) {}
};

}  // namespace

void RowSource::read_design(int64_t, int64_t, const std::vector<std::string>&, DesignBlock&) const {
  throw std::logic_error("this row source has no plan indices for a design's statistics");
}

void SampleRowsSource::read_design(int64_t first, int64_t count, const std::vector<std::string>& outputs,
                                   DesignBlock& b) const {
  if (first < 0 || count < 0 || first + count > rows())
    throw std::out_of_range("SampleRowsSource: rows " + std::to_string(first) + " + " + std::to_string(count) +
                            " outside 0 .. " + std::to_string(rows()));
  const auto n = static_cast<std::size_t>(count);
  b.state.resize(n);
  b.index.resize(n);
  b.values.assign(outputs.size(), std::vector<double>(n, kNotEvaluated));
  for (std::size_t k = 0; k < n; ++k) {
    const SampleRow& r = rows_[static_cast<std::size_t>(first) + k];
    b.state[k] = state_of_status(r.status);
    b.index[k] = r.index;
    for (std::size_t q = 0; q < outputs.size(); ++q) {
      NumberByName v{outputs[q]};
      visit_sample_outputs(r, v);
      if (!v.found) throw std::invalid_argument("no number output " + outputs[q]);
      b.values[q][k] = v.value;
    }
  }
}

RowState state_of_status(std::string_view status) {
  status = status.substr(0, status.find('\0'));
  return status == "ok" ? RowState::ok : status == "error" ? RowState::error : RowState::other;
}

SampleRowsSource::SampleRowsSource(const std::vector<SampleRow>& rows, std::size_t n_parameters)
    : rows_(rows), n_parameters_(n_parameters) {
  for (const SampleRow& r : rows_)
    if (r.parameters.size() != n_parameters_)
      throw std::invalid_argument("summarize: sample " + std::to_string(r.index) + " has " +
                                  std::to_string(r.parameters.size()) + " parameters, expected " +
                                  std::to_string(n_parameters_));
}

void SampleRowsSource::read(int64_t first, int64_t count, int parameter, RowBlock& b) const {
  if (first < 0 || count < 0 || first + count > rows())
    throw std::out_of_range("SampleRowsSource: rows " + std::to_string(first) + " + " + std::to_string(count) +
                            " outside 0 .. " + std::to_string(rows()));
  const auto n = static_cast<std::size_t>(count);
  b.state.resize(n);
  b.values.resize(summarised_outputs().size());
  for (std::vector<double>& column : b.values) column.resize(n);
  b.parameter.resize(parameter == kNoParameter ? 0 : n);
  for (std::size_t k = 0; k < n; ++k) {
    const SampleRow& r = rows_[static_cast<std::size_t>(first) + k];
    b.state[k] = state_of_status(r.status);
    visit_sample_outputs(r, SummarisedValues{b, k});
    if (parameter != kNoParameter) b.parameter[k] = r.parameters.at(static_cast<std::size_t>(parameter));
  }
}

}  // namespace buckle::io
