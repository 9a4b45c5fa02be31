#include "engine/io/csv_export.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

namespace buckle::io {
namespace {

// The fixed columns before the parameters; kCompleted is left out of the default columns
// unless every row is exported.
constexpr const char* kCompleted = "completed";
const char* const kLeading[] = {"index", "seed", kCompleted, "status", "message"};

// A row's outputs as fields, in list order.
struct OutputFields {
  std::vector<std::string>& out;
  void number(const OutputInfo&, double v) { out.push_back(csv_number(v)); }
  void integer(const OutputInfo&, int v) { out.push_back(std::to_string(v)); }
  void choice(const OutputInfo&, const std::string& v, ChoiceValues) { out.push_back(csv_field(v)); }
};

// Every field of a row, in csv_columns order.
void row_fields(const SampleRow& row, bool completed, std::vector<std::string>& fields) {
  fields.clear();
  fields.push_back(std::to_string(row.index));
  fields.push_back(std::to_string(row.seed));
  fields.push_back(completed ? "1" : "0");
  fields.push_back(csv_field(row.status));
  fields.push_back(csv_field(row.message));
  for (double p : row.parameters) fields.push_back(csv_number(p));
  visit_sample_outputs(row, OutputFields{fields});
}

void write_record(std::ostream& out, const std::vector<std::string>& fields, const std::vector<std::size_t>& chosen) {
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    if (k) out << ',';
    out << fields[chosen[k]];
  }
  out << "\r\n";
}

}  // namespace

std::vector<CsvColumn> csv_columns(const FileLayout& layout) {
  std::vector<CsvColumn> columns;
  for (const char* name : kLeading) columns.push_back({name, ""});
  for (std::size_t j = 0; j < layout.parameter_names.size(); ++j)
    columns.push_back({layout.parameter_names[j], j < layout.parameter_units.size() ? layout.parameter_units[j] : ""});
  for (const OutputDeclaration& d : sample_output_list())
    columns.push_back({std::string(d.info.name), d.kind == OutputKind::number ? std::string(d.info.unit) : ""});
  return columns;
}

std::vector<std::string> default_csv_columns(const FileLayout& layout, bool all_rows) {
  std::vector<std::string> names;
  for (const CsvColumn& c : csv_columns(layout))
    if (all_rows || c.name != kCompleted) names.push_back(c.name);
  return names;
}

std::vector<std::size_t> select_csv_columns(const std::vector<CsvColumn>& available,
                                            const std::vector<std::string>& names) {
  auto valid = [&] {
    std::string list;
    for (const CsvColumn& c : available) list += (list.empty() ? "" : ", ") + c.name;
    return list;
  };
  std::vector<std::size_t> chosen;
  std::set<std::string> seen;
  for (const std::string& name : names) {
    std::size_t k = 0;
    while (k < available.size() && available[k].name != name) ++k;
    if (k == available.size())
      throw ExportInputError("unknown column '" + name + "'; the columns of this file are: " + valid());
    if (!seen.insert(name).second) throw ExportInputError("column '" + name + "' is given twice");
    chosen.push_back(k);
  }
  return chosen;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double x) {
  if (std::isnan(x)) return "";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

int64_t write_csv(const ResultsFile& file, const CsvExportOptions& options, std::ostream& out) {
  const FileLayout& layout = file.layout();
  const std::vector<CsvColumn> available = csv_columns(layout);
  const std::vector<std::size_t> chosen = select_csv_columns(
      available, options.columns.empty() ? default_csv_columns(layout, options.all_rows) : options.columns);

  std::vector<std::string> fields;
  for (const CsvColumn& c : available) fields.push_back(csv_field(c.header()));
  write_record(out, fields, chosen);
  int64_t written = 0;
  for (int64_t first = 0; first < layout.n_samples_in_file; first += kBlockRows) {
    const int64_t count = std::min<int64_t>(kBlockRows, layout.n_samples_in_file - first);
    const std::vector<uint8_t> completed = file.completed(first, count);
    if (!options.all_rows && std::none_of(completed.begin(), completed.end(), [](uint8_t c) { return c == 1; }))
      continue;
    const std::vector<SampleRow> rows = file.read_rows(first, count);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (completed[k] != 1 && !options.all_rows) continue;
      row_fields(rows[k], completed[k] == 1, fields);
      write_record(out, fields, chosen);
      ++written;
    }
  }
  return written;
}

}  // namespace buckle::io
