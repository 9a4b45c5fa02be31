// libFuzzer entry point: any byte string as a study file. parse_study_text must either return
// a validated StudyDefinition or throw one of its documented errors (StudyFileError with a
// position, InvalidParameter, std::runtime_error); anything else (a crash, a sanitizer report,
// another exception type, a hang) is a bug. A returned study must survive being re-validated.
//
//   build-fuzz/bin/study_parser_fuzz -max_total_time=60 CORPUS_DIR studies tests/fuzz/corpus

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const buckle::study::StudyDefinition s = buckle::study::parse_study_text(text, "fuzz.toml");
    s.model.validate();  // what parsing accepted is physically valid
  } catch (const std::runtime_error&) {
    // StudyFileError and InvalidParameter derive from it: the documented refusals. A
    // std::logic_error (out_of_range, invalid_argument, ...) escapes and is reported.
  }
  return 0;
}
