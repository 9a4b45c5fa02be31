#pragma once
// The /samples rows of a results file as CSV, for spreadsheets and pandas (`buckle export
// FILE.h5 --csv`).
//
// The format:
//  - RFC 4180: fields separated by ",", every record (the header too) ends in CRLF; a field
//    that holds a comma, a double quote, CR or LF is enclosed in double quotes, with each
//    double quote inside doubled (csv_field). Any other field is written as it is.
//  - One header row. Each column is named by its name (what --columns takes) followed by
//    " [unit]" where it has units: a varied parameter by its study path and its
//    /samples/parameter_units entry (`model.support_A.k_r_y [N m/rad]`), a per-sample output by
//    its /samples dataset name and units attribute (`F_max_N [N]`, `F_max_over_F_cr [1]`,
//    1 = dimensionless). index, seed, completed, status, message, the outcomes
//    (ramp_outcome, eigen_outcome) and unstable_mode have no units and no brackets.
//    pandas.read_csv(path) gives these strings as the column names.
//  - The columns, in this order (csv_columns): index (the sample's index in the study's
//    plan), seed (its random stream's seed), completed (only with all_rows: 1 = the row is
//    committed, 0 = it never finished and holds fill values), status (ok | error | pending),
//    message (why a sample failed), the varied parameters in the file's order, then every
//    per-sample output in the order of sample_outputs.h. `columns` selects and orders them by
//    name; `completed` may be selected without all_rows too.
//  - Rows: those with completed = 1, in the file's row order (a whole or merged study: sample
//    index order); with all_rows every row.
//  - Numbers (csv_number): the shortest decimal that reads back as the same double
//    (std::to_chars: 0.1, 1e-07, 7.58e+10); NaN ("not evaluated") as an empty field,
//    which pandas reads as NaN and a spreadsheet as an empty cell; infinities as inf and -inf.
//    Integers as integers (seed is an unsigned 64-bit number). Strings as stored (without
//    the padding of their fixed length).

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/results_file.h"

namespace buckle::io {

// A request the file cannot satisfy (a column it does not have, a column given twice). The
// message names the column and lists the valid ones.
class ExportInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct CsvColumn {
  std::string name;  // what --columns takes: "index", "F_max_N", "model.support_A.k_r_y"
  std::string unit;  // "" where the column has no units
  // The header field: "name [unit]", or "name" without units.
  std::string header() const { return unit.empty() ? name : name + " [" + unit + "]"; }
};

// Every column a file of this layout can export, in the order above (completed included).
std::vector<CsvColumn> csv_columns(const FileLayout& layout);

// The columns written when none are asked for: all of csv_columns, without completed unless
// all_rows.
std::vector<std::string> default_csv_columns(const FileLayout& layout, bool all_rows);

// Positions in `available` of the columns `names`, in that order. Throws ExportInputError for
// a name that is not a column ("unknown column 'F_max'; the columns of this file are: index,
// seed, ...") or that is given twice.
std::vector<std::size_t> select_csv_columns(const std::vector<CsvColumn>& available,
                                            const std::vector<std::string>& names);

// One field quoted as RFC 4180 asks: as it is, or in double quotes (with " doubled) when it
// holds a comma, a double quote, CR or LF.
std::string csv_field(std::string_view text);
// A double as above: "" for NaN, "inf" / "-inf", else the shortest round-trip decimal.
std::string csv_number(double x);

struct CsvExportOptions {
  std::vector<std::string> columns;  // names in output order; empty: default_csv_columns
  bool all_rows = false;             // also the rows with completed = 0
};

// Writes the header and the rows of `file` to `out`; returns the number of rows written
// (without the header). Throws ExportInputError for bad columns (before writing anything) and
// ResultsFileError when the file cannot be read.
int64_t write_csv(const ResultsFile& file, const CsvExportOptions& options, std::ostream& out);

}  // namespace buckle::io
