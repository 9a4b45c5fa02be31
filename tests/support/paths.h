#pragma once
// Locations the tests need: the source tree (study files, reference data) and the buckle binary.
// Set by CTest through the environment (tests/CMakeLists.txt).

#include <string>

namespace buckle::test {

std::string source_dir();    // BUCKLE_SOURCE_DIR
std::string buckle_binary(); // BUCKLE_BINARY

// Runs a shell command, returns its exit code and captures stdout (+ stderr if asked).
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult run_command(const std::string& command, bool merge_stderr = true);

// `s` in single quotes for the shell (the test paths contain no single quote).
inline std::string shell_quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace buckle::test
