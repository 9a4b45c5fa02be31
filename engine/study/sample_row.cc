#include "engine/study/sample_row.h"

namespace buckle::study {

io::SampleRow to_sample_row(const SampleOutcome& o) {
  io::SampleRow r;
  r.index = o.index;
  r.seed = o.seed;
  r.parameters = o.parameters;
  r.status = o.ok ? "ok" : "error";
  r.message = o.message;
  r.F_max_N = o.F_max_N;
  r.F_max_over_F_cr = o.F_max_N / o.F_cr_N;
  r.F_max_eigen_N = o.F_max_eigen_N;
  r.F_adm_passive_N = o.F_adm_passive_N;
  r.F_cr_N = o.F_cr_N;
  r.F_cr_reduced_N = o.F_cr_reduced_N;
  r.ramp_outcome = o.ramp_outcome;
  r.eigen_outcome = o.eigen_outcome;
  r.unstable_frequency_Hz = o.unstable_frequency_Hz;
  r.unstable_growth_rate_per_s = o.unstable_growth_rate_per_s;
  r.unstable_mode = o.unstable_mode;
  r.wall_time_s = o.wall_time_s;
  return r;
}

}  // namespace buckle::study
