#include "engine/study/mpi_wire.h"

#include <stdexcept>

namespace buckle::study {

void encode_outcome(parallel::ByteWriter& w, const SampleOutcome& o) {
  w.put<int64_t>(o.index);
  w.put<uint64_t>(o.seed);
  w.put_vector(o.parameters);
  w.put<uint8_t>(o.ok ? 1 : 0);
  w.put_string(o.message);
  w.put(o.F_cr_N);
  w.put(o.F_cr_reduced_N);
  w.put(o.F_max_N);
  w.put(o.F_max_eigen_N);
  w.put(o.F_adm_passive_N);
  w.put_string(o.ramp_outcome);
  w.put_string(o.eigen_outcome);
  w.put(o.unstable_frequency_Hz);
  w.put(o.unstable_growth_rate_per_s);
  w.put<int32_t>(o.unstable_mode);
  w.put(o.wall_time_s);
  w.put<int64_t>(o.ramp_steps);
  w.put_string(o.passive_outcome);
  w.put<uint64_t>(o.traces.size());
  for (const Trace& t : o.traces) {
    w.put_string(t.kind);
    w.put_vector(t.t_s);
    w.put_vector(t.F_x_N);
    w.put_vector(t.v_c_m);
    w.put_vector(t.w_c_m);
    w.put_vector(t.u_N);
    w.put_vector(t.strain);
  }
}

SampleOutcome decode_outcome(parallel::ByteReader& r) {
  SampleOutcome o;
  o.index = r.get<int64_t>();
  o.seed = r.get<uint64_t>();
  o.parameters = r.get_vector<double>();
  o.ok = r.get<uint8_t>() != 0;
  o.message = r.get_string();
  o.F_cr_N = r.get<double>();
  o.F_cr_reduced_N = r.get<double>();
  o.F_max_N = r.get<double>();
  o.F_max_eigen_N = r.get<double>();
  o.F_adm_passive_N = r.get<double>();
  o.ramp_outcome = r.get_string();
  o.eigen_outcome = r.get_string();
  o.unstable_frequency_Hz = r.get<double>();
  o.unstable_growth_rate_per_s = r.get<double>();
  o.unstable_mode = r.get<int32_t>();
  o.wall_time_s = r.get<double>();
  o.ramp_steps = r.get<int64_t>();
  o.passive_outcome = r.get_string();
  const uint64_t n = r.get<uint64_t>();
  for (uint64_t k = 0; k < n; ++k) {
    Trace t;
    t.kind = r.get_string();
    t.t_s = r.get_vector<double>();
    t.F_x_N = r.get_vector<double>();
    t.v_c_m = r.get_vector<double>();
    t.w_c_m = r.get_vector<double>();
    t.u_N = r.get_vector<std::array<double, 4>>();
    t.strain = r.get_vector<std::array<double, 4>>();
    o.traces.push_back(std::move(t));
  }
  return o;
}

parallel::Bytes encode_outcome(const SampleOutcome& o) {
  parallel::ByteWriter w;
  encode_outcome(w, o);
  return w.take();
}

SampleOutcome decode_outcome(const parallel::Bytes& bytes) {
  parallel::ByteReader r(bytes);
  SampleOutcome o = decode_outcome(r);
  if (!r.at_end()) throw std::runtime_error("sample outcome message has trailing bytes");
  return o;
}

}  // namespace buckle::study
