// libFuzzer entry point: any byte string as a study file. parse_study_text must either return
// a validated StudyDefinition or refuse it with one of the errors the CLI reports as bad input,
// exit code 2 (StudyFileError with a position, InvalidParameter; cli_common.cc, run_guarded);
// anything else (a crash, a sanitizer report, another exception type, which the CLI would
// report as exit 3 "internal error", a hang) is a bug. A returned study must survive being
// re-validated, and its sample count lie in 0..kMaxSamples.
//
//   build-fuzz/bin/study_parser_fuzz -dict=tests/fuzz/study.dict -max_total_time=60 CORPUS_DIR studies tests/fuzz/corpus

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "engine/model/invalid_parameter.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_file_error.h"
#include "engine/study/study_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const buckle::study::StudyDefinition s = buckle::study::parse_study_text(text, "fuzz.toml");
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
  return 0;
}
