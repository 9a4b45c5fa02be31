// libFuzzer entry point: any byte string as a study file. parse_study_text must either return
// a validated StudyDefinition or refuse it with one of the errors the CLI reports as bad input,
// exit code 2 (StudyFileError with a position, InvalidParameter; cli_common.cc, run_guarded);
// anything else (a crash, a sanitizer report, another exception type, which the CLI would
// report as exit 3 "internal error", a hang) is a bug. A returned study must survive being
// re-validated, and its sample count lie in 0..kMaxSamples. The same input, cut into lines, is
// also given as --set overrides (study/study_overrides.h) of a small study, with the same rules.
//
//   build-fuzz/bin/study_parser_fuzz -dict=tests/fuzz/study.dict -max_total_time=60 CORPUS_DIR studies tests/fuzz/corpus

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "engine/model/invalid_parameter.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_file_error.h"
#include "engine/study/study_parser.h"

namespace {

// The input's lines (at most 8) as override arguments.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size() && lines.size() < 8) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

constexpr const char* kSmallStudy =
    "[model]\nnodes = 9\n[sweep]\nmethod = \"grid\"\n[[sweep.parameter]]\npath = \"imperfection.force_N\"\n"
    "values = [1.0, 2.0]\n";

void check(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    const buckle::study::StudyDefinition s = buckle::study::parse_study_text(text, "fuzz.toml", overrides);
    s.model.validate();  // what parsing accepted is physically valid
    const long long n = s.sweep.sample_count();
    if (n < 0 || n > buckle::study::SweepDefinition::kMaxSamples) {
      std::fprintf(stderr, "accepted a sweep of %lld samples\n", n);
      std::abort();
    }
  } catch (const buckle::study::StudyFileError&) {
  } catch (const buckle::InvalidParameter&) {
    // The documented refusals (exit code 2).
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exit code 3 (internal error) for this input: %s\n", e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check(text, {});
  check(kSmallStudy, lines_of(text));
  return 0;
}
