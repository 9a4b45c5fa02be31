#include "engine/evaluation/sample_row.h"

namespace buckle::study {

io::SampleRow to_sample_row(const SampleOutcome& o) {
  io::SampleRow r;
  static_cast<io::SampleOutputs&>(r) = o;
  r.index = o.index;
  r.seed = o.seed;
  r.parameters = o.parameters;
  r.status = o.ok ? "ok" : "error";
  r.message = o.message;
  return r;
}

}  // namespace buckle::study
