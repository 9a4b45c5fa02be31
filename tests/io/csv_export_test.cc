// CSV export of a results file (engine/io/csv_export.h): RFC 4180 quoting, numbers that read
// back to the same double, NaN as an empty field, the columns and their headers, column
// selection and its errors, and the rows of a file (completed only, or all with their flag).
// tests/scripts/test_export.py reads `buckle export` output of an engine-made file with
// Python's csv module and compares it with h5py.

#include "engine/io/csv_export.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tests/io/results_fixtures.h"

namespace buckle::io::test {
namespace {

std::vector<std::string> lines_of(const std::string& text) {  // records end in CRLF
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find("\r\n", start)) != std::string::npos; start = end + 2)
    lines.push_back(text.substr(start, end - start));
  EXPECT_EQ(start, text.size()) << "text after the last CRLF";
  return lines;
}

std::vector<std::string> split_commas(const std::string& line) {  // for records without quotes
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t end; (end = line.find(',', start)) != std::string::npos; start = end + 1)
    fields.push_back(line.substr(start, end - start));
  fields.push_back(line.substr(start));
  return fields;
}

std::string export_text(const ResultsFile& f, const CsvExportOptions& o, int64_t* rows = nullptr) {
  std::ostringstream out;
  const int64_t n = write_csv(f, o, out);
  if (rows) *rows = n;
  return out.str();
}

TEST(CsvExport, FieldsAreQuotedAsRfc4180Says) {
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("held"), "held");
  EXPECT_EQ(csv_field("a b; c\t'd'"), "a b; c\t'd'");  // nothing that needs quotes
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("\""), "\"\"\"\"");
  EXPECT_EQ(csv_field("line 1\nline 2"), "\"line 1\nline 2\"");
  EXPECT_EQ(csv_field("cr\rhere"), "\"cr\rhere\"");
  EXPECT_EQ(csv_field("k = -1.5: must be >= 0, in [0, 1e+12] N m/rad"),
            "\"k = -1.5: must be >= 0, in [0, 1e+12] N m/rad\"");
  EXPECT_EQ(csv_field("µ = 3 \xc2\xb0, \"x\""), "\"µ = 3 \xc2\xb0, \"\"x\"\"\"");  // bytes kept
}

TEST(CsvExport, NumbersReadBackToTheSameDouble) {
  EXPECT_EQ(csv_number(std::nan("")), "");
  EXPECT_EQ(csv_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(csv_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(csv_number(0.1), "0.1");
  EXPECT_EQ(csv_number(4000.0), "4000");
  EXPECT_EQ(csv_number(1e-7), "1e-07");
  EXPECT_EQ(csv_number(-0.0), "-0");
  const double values[] = {1.0 / 3.0,  3206.2081904466,  2.0 / 3.0 * 1e300, 5e-324, 2.2250738585072014e-308,
                           -192.4,     1e16 + 2,         0.1 + 0.2,         std::numeric_limits<double>::max(),
                           7.58e10,    std::nextafter(1.0, 2.0)};
  for (double x : values) {
    const std::string s = csv_number(x);
    char* end = nullptr;
    const double back = std::strtod(s.c_str(), &end);
    EXPECT_EQ(*end, '\0') << s;
    EXPECT_EQ(std::bit_cast<uint64_t>(back), std::bit_cast<uint64_t>(x)) << s;
    EXPECT_LE(s.size(), 24u) << s;
  }
}

TEST(CsvExport, ColumnsNameParametersAndOutputsWithTheirUnits) {
  const FileLayout layout = test_layout();  // parameters k_r_y [N m], q1 [1], ramp rate [N/s]
  std::vector<std::string> headers;
  for (const CsvColumn& c : csv_columns(layout)) headers.push_back(c.header());
  const std::vector<std::string> expected = {
      "index", "seed", "completed", "status", "message",
      "model.support_A.k_r_y [N m]", "controller.q.q1 [1]", "simulation.ramp_rate_N_per_s [N/s]",
      "F_max_N [N]", "F_max_over_F_cr [1]", "F_max_eigen_N [N]", "F_adm_passive_N [N]", "F_cr_N [N]",
      "F_cr_reduced_N [N]", "peak_stack_force_N [N]", "peak_stroke_m [m]", "ramp_outcome", "eigen_outcome",
      "unstable_frequency_Hz [Hz]", "unstable_growth_rate_per_s [1/s]", "unstable_mode", "F_max_robust_N [N]",
      "robust_ceiling_N [N]", "wall_time_s [s]"};
  EXPECT_EQ(headers, expected);
  // Every per-sample output is a column, in list order, after the parameters.
  std::vector<std::string> outputs;
  for (const OutputDeclaration& d : sample_output_list()) outputs.emplace_back(d.info.name);
  const std::vector<CsvColumn> columns = csv_columns(layout);
  ASSERT_EQ(columns.size(), 5 + 3 + outputs.size());
  for (std::size_t k = 0; k < outputs.size(); ++k) EXPECT_EQ(columns[8 + k].name, outputs[k]);

  std::vector<std::string> all = default_csv_columns(layout, true), completed_only = default_csv_columns(layout, false);
  EXPECT_EQ(all.size(), columns.size());
  ASSERT_EQ(completed_only.size(), columns.size() - 1);
  EXPECT_EQ(completed_only[2], "status");  // no "completed" column
}

TEST(CsvExport, SelectsColumnsByNameInTheGivenOrder) {
  const std::vector<CsvColumn> columns = csv_columns(test_layout());
  EXPECT_EQ(select_csv_columns(columns, {"F_max_N", "index", "controller.q.q1"}),
            (std::vector<std::size_t>{8, 0, 6}));
  EXPECT_TRUE(select_csv_columns(columns, {}).empty());
  try {
    (void)select_csv_columns(columns, {"index", "F_max"});
    ADD_FAILURE() << "no error for an unknown column";
  } catch (const ExportInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown column 'F_max'"), std::string::npos) << m;
    for (const CsvColumn& c : columns) EXPECT_NE(m.find(c.name), std::string::npos) << m << "\nmissing: " << c.name;
    EXPECT_EQ(m.find("[N]"), std::string::npos) << "names, not headers: " << m;
  }
  try {
    (void)select_csv_columns(columns, {"status", "seed", "status"});
    ADD_FAILURE() << "no error for a repeated column";
  } catch (const ExportInputError& e) {
    EXPECT_NE(std::string(e.what()).find("column 'status' is given twice"), std::string::npos) << e.what();
  }
  // The bracketed header is not a name.
  EXPECT_THROW((void)select_csv_columns(columns, {"F_max_N [N]"}), ExportInputError);
}

// A file of 6 rows: rows 0..3 written (row 1 an error whose message holds a comma, quotes and a
// newline), rows 4 and 5 never written (completed = 0, fill values).
class CsvExportFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("r.h5");
    ResultsFile f = ResultsFile::create(path_, test_layout(6), shard_root(6), test_nominal(), false);
    for (int64_t k = 0; k < 4; ++k) {
      rows_.push_back(row_from(3 * k + 1, k));
      if (k == 1) {
        rows_.back().status = "error";
        rows_.back().message = "failed: a, \"b\"\nand c";
      }
      f.write_row(k, rows_.back());
    }
    f.close();
  }

  TempDir dir_;
  std::string path_;
  std::vector<SampleRow> rows_;
};

// The fields export writes for row r, in csv_columns order (without completed), spelled here
// from the row: numbers by csv_number, which NumbersReadBackToTheSameDouble checks.
std::vector<std::string> expected_fields(const SampleRow& r) {
  std::vector<std::string> f = {std::to_string(r.index), std::to_string(r.seed), csv_field(r.status),
                                csv_field(r.message)};
  for (double p : r.parameters) f.push_back(csv_number(p));
  for (double v : {r.F_max_N, r.F_max_over_F_cr, r.F_max_eigen_N, r.F_adm_passive_N, r.F_cr_N, r.F_cr_reduced_N,
                   r.peak_stack_force_N, r.peak_stroke_m})
    f.push_back(csv_number(v));
  f.push_back(r.ramp_outcome);
  f.push_back(r.eigen_outcome);
  f.push_back(csv_number(r.unstable_frequency_Hz));
  f.push_back(csv_number(r.unstable_growth_rate_per_s));
  f.push_back(std::to_string(r.unstable_mode));
  f.push_back(csv_number(r.F_max_robust_N));
  f.push_back(csv_number(r.robust_ceiling_N));
  f.push_back(csv_number(r.wall_time_s));
  return f;
}

std::string joined(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t k = 0; k < fields.size(); ++k) s += (k ? "," : "") + fields[k];
  return s;
}

TEST_F(CsvExportFile, WritesTheCompletedRowsWithEveryColumn) {
  const ResultsFile f = ResultsFile::open_existing(path_, false);
  int64_t n = 0;
  const std::string text = export_text(f, {}, &n);
  EXPECT_EQ(n, 4);
  std::vector<std::string> header;
  for (const std::string& name : default_csv_columns(f.layout(), false))
    for (const CsvColumn& c : csv_columns(f.layout()))
      if (c.name == name) header.push_back(c.header());
  std::string expected = joined(header) + "\r\n";
  for (const SampleRow& r : rows_) expected += joined(expected_fields(r)) + "\r\n";
  EXPECT_EQ(text, expected);
  // Row 1's message, quoted; NaN (row 0's F_max_eigen_N, row_from: v % 3 == 0) as an empty field.
  EXPECT_NE(text.find(",error,\"failed: a, \"\"b\"\"\nand c\",1.5,"), std::string::npos) << text;
  const std::vector<std::string> row0 = split_commas(lines_of(text).at(1));
  EXPECT_EQ(row0.at(9), "");      // F_max_eigen_N
  EXPECT_EQ(row0.at(7), "3000");  // F_max_N
  EXPECT_EQ(row0.at(1), std::to_string(rows_[0].seed));  // beyond int64: unsigned
}

TEST_F(CsvExportFile, AllRowsAddTheNeverCompletedOnesWithTheirFlag) {
  const ResultsFile f = ResultsFile::open_existing(path_, false);
  int64_t n = 0;
  const std::string text = export_text(f, {{}, true}, &n);
  EXPECT_EQ(n, 6);
  const std::vector<std::string> lines = lines_of(text);
  ASSERT_EQ(lines.size(), 7u);  // header + 6 rows (row 1's message holds a newline inside quotes)
  EXPECT_EQ(split_commas(lines[0]).at(2), "completed");
  EXPECT_EQ(split_commas(lines[1]).at(2), "1");
  // Rows 4 and 5: index -1, seed 0, not completed, pending, every number NaN.
  std::vector<std::string> pending = {"-1", "0", "0", "pending", ""};
  for (int j = 0; j < 3; ++j) pending.push_back("");
  for (int j = 0; j < 8; ++j) pending.push_back("");  // the number outputs before ramp_outcome
  for (const char* x : {"", "", "", "", "0", "", "", ""}) pending.push_back(x);
  EXPECT_EQ(split_commas(lines[5]), pending);
  EXPECT_EQ(split_commas(lines[6]), pending);
}

TEST_F(CsvExportFile, WritesTheSelectedColumnsInTheirOrder) {
  const ResultsFile f = ResultsFile::open_existing(path_, false);
  const std::string text =
      export_text(f, {{"F_max_N", "completed", "controller.q.q1", "index", "ramp_outcome"}, false});
  std::string expected = "F_max_N [N],completed,controller.q.q1 [1],index,ramp_outcome\r\n";
  for (const SampleRow& r : rows_)
    expected += csv_number(r.F_max_N) + ",1," + csv_number(r.parameters[1]) + "," + std::to_string(r.index) + "," +
                r.ramp_outcome + "\r\n";
  EXPECT_EQ(text, expected);
}

TEST_F(CsvExportFile, AnUnknownColumnWritesNothing) {
  const ResultsFile f = ResultsFile::open_existing(path_, false);
  std::ostringstream out;
  EXPECT_THROW(write_csv(f, {{"index", "nodes"}, false}, out), ExportInputError);
  EXPECT_EQ(out.str(), "");
}

// More rows than one block of the reader (kBlockRows): every committed row once, in order.
TEST(CsvExport, ReadsFilesLargerThanOneBlock) {
  TempDir dir;
  const std::string path = dir.file("big.h5");
  const int64_t rows = kBlockRows + 5;
  {
    ResultsFile f = ResultsFile::create(path, test_layout(rows), shard_root(rows), test_nominal(), false);
    for (int64_t k = 0; k < rows; ++k)
      if (k != 7 && k != kBlockRows + 1) f.write_row(k, row_from(3 * k + 1, k));
    f.close();
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  int64_t n = 0;
  const std::vector<std::string> lines = lines_of(export_text(f, {{"index", "F_max_N"}, false}, &n));
  EXPECT_EQ(n, rows - 2);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(rows - 1));
  for (int64_t k = 0, line = 1; k < rows; ++k) {
    if (k == 7 || k == kBlockRows + 1) continue;
    EXPECT_EQ(lines[static_cast<std::size_t>(line++)], std::to_string(3 * k + 1) + "," + csv_number(3000.0 + k));
  }
}

}  // namespace
}  // namespace buckle::io::test
