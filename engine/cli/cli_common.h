#pragma once
// Shared pieces of the buckle subcommands: exit codes and the error boundary.

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/io/json_number.h"

namespace buckle::cli {

enum ExitCode : int {
  kSuccess = 0,
  kSomeSamplesFailed = 1,  // the run finished; the results file says which samples failed
  kBadInput = 2,           // study file or arguments (the message names file, line:column, key),
                           // a results file that cannot be written or read (disk full, damaged),
                           // numbers no solver can handle (numerics/numerical_failure.h)
  kInternalError = 3,      // a bug (message on stderr); no input reaches it
  kInterrupted = 130,      // Ctrl-C: the results file is valid up to its last flush
};

// The command being run and whether it prints JSON (--json), set once by main before the
// command's body: every JSON object printed carries "buckle_version" and "schema"
// ("buckle-<command>/<json_schema_version>"), and under --json an error is also a JSON object on stdout
// ({"error": {"message", "exit_code"}}, schema "buckle-error/1"), with the same exit code.
void set_output_context(const std::string& command, bool json);

// The version of a command's JSON: 1, but 2 for simulate (its status names the normal end of
// the ramp "deflection_limit_reached", version 1 "failed_deflection").
int json_schema_version(const std::string& command);

// One error: `line` on stderr (unless already printed there), and under --json its object on
// stdout. Returns `code`.
int report_error(const std::string& line, int code, bool to_stderr = true);

// Runs a subcommand body; turns StudyFileError / InvalidParameter / RunInputError /
// ResultsFileError / ExportInputError / DesignFailure / NumericalFailure / CLI errors into a
// one-line message on stderr and exit code 2, other exceptions into exit code 3.
int run_guarded(const std::function<int()>& body);

// A file name option that may be left out but not given empty (-o '' is refused, exit 2).
const CLI::Validator& non_empty_path();

// Prints JSON with 2-space indentation and a newline; with timing = false without any
// "wall_time_s" member (at any depth), so that two outputs can be compared with diff
// (--no-timing).
void print_json(const nlohmann::json& j, bool timing = true);

// The help line of --no-timing (commands whose JSON holds a wall time).
inline constexpr const char* kNoTimingHelp = "leave wall_time_s out of the JSON (two outputs then diff cleanly)";

// JSON number or null for non-finite values.
using io::number_or_null;

}  // namespace buckle::cli
