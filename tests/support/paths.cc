#include "tests/support/paths.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <sys/wait.h>

namespace buckle::test {

static std::string env_or_throw(const char* name) {
  const char* v = std::getenv(name);
  if (!v) throw std::runtime_error(std::string(name) + " is not set (run the tests through ctest)");
  return v;
}

std::string source_dir() { return env_or_throw("BUCKLE_SOURCE_DIR"); }
std::string buckle_binary() { return env_or_throw("BUCKLE_BINARY"); }

CommandResult run_command(const std::string& command, bool merge_stderr) {
  CommandResult r;
  const std::string full = command + (merge_stderr ? " 2>&1" : "");
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace buckle::test
