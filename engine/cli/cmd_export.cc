// buckle export FILE.h5 --csv [--columns a,b,...] [--all] [-o OUT.csv [--force]]: the /samples
// rows of a results file as CSV (engine/io/csv_export.h), on stdout or into OUT.csv.

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/io/check_results.h"
#include "engine/io/csv_export.h"
#include "engine/io/results_file.h"

namespace buckle::cli {
namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string path;
  bool csv = false;
  std::string output;
  bool force = false;
  io::CsvExportOptions csv_options;
};

// Nothing of the file is read before it passes check-results' checks; a file that cannot be
// opened at all (missing, not HDF5, not a buckle results file) is refused by open_existing,
// in its words.
io::ResultsFile open_checked(const std::string& path) {
  const io::CheckReport check = io::check_results_file(path);
  if (!check.ok()) {
    if (!check.opened) (void)io::ResultsFile::open_existing(path, false);
    throw io::ExportInputError(path + ": not a valid results file: " + io::first_problem_line(check));
  }
  return io::ResultsFile::open_existing(path, false);
}

// Writes into a temporary file beside `output` and renames it into place, so that a failed
// export leaves no partial CSV (and an existing one as it was).
void write_file(const io::ResultsFile& file, const ExportOptions& o) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(o.output, ec)) && !o.force)
    throw io::ExportInputError(o.output + ": already exists; use --force to overwrite it");
  if (fs::exists(o.output, ec) && fs::equivalent(o.output, o.path, ec))
    throw io::ExportInputError(o.output + ": is the results file being exported; write the CSV elsewhere");
  const fs::path target(o.output);
  const fs::path temp =
      target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(getpid()));
  {
    errno = 0;
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
      throw io::ExportInputError("cannot write '" + o.output + "': " +
                                 (fs::is_directory(dir, ec) ? std::string(std::strerror(errno))
                                                            : "directory '" + dir.string() + "' does not exist"));
    }
    try {
      io::write_csv(file, o.csv_options, out);
    } catch (...) {
      out.close();
      fs::remove(temp, ec);
      throw;
    }
    out.close();
    if (!out) {
      fs::remove(temp, ec);
      throw io::ExportInputError("cannot write '" + o.output + "': the write failed (disk full?)");
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw io::ExportInputError("cannot write '" + o.output + "': rename: " + ec.message());
  }
}

int run_export(const ExportOptions& o) {
  const io::ResultsFile file = open_checked(o.path);
  if (o.output.empty()) {
    io::write_csv(file, o.csv_options, std::cout);
    std::cout.flush();
    if (!std::cout) throw io::ExportInputError("cannot write the CSV to standard output");
  } else {
    write_file(file, o);
  }
  return kSuccess;
}

}  // namespace

Handler add_export_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "The /samples rows of a results file as CSV (RFC 4180, CRLF line ends) for spreadsheets\n"
      "and pandas: one header row naming each column with its unit in brackets\n"
      "('model.support_A.k_r_y [N m/rad]', 'F_max_N [N]'), then one record per completed row\n"
      "(index, seed, status, message, the varied parameters, every per-sample output).\n"
      "Numbers round-trip exactly; NaN (not evaluated) is an empty field.\n"
      "Examples:\n"
      "  buckle export results/mc.h5 --csv -o results/mc.csv\n"
      "  buckle export results/mc.h5 --csv --columns index,model.support_A.k_r_y,F_max_N\n"
      "  python3 -c \"import pandas; print(pandas.read_csv('results/mc.csv').describe())\"");
  cmd->add_option("FILE", o->path, "results file (HDF5)")->required();
  cmd->add_flag("--csv", o->csv, "write CSV (the format; required)")->required();
  cmd->add_option("--columns", o->csv_options.columns,
                  "columns to write, by name (without the unit), in this order; default: all")
      ->delimiter(',');
  cmd->add_flag("--all", o->csv_options.all_rows,
                "also the rows that never completed (fill values), with a column 'completed' (0 or 1)");
  cmd->add_option("-o,--output", o->output, "write the CSV into this file instead of standard output")
      ->check(non_empty_path());
  cmd->add_flag("--force", o->force, "overwrite an existing output file");
  return [o] { return run_export(*o); };
}

}  // namespace buckle::cli
