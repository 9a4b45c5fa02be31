#include "engine/parallel/mpi_wire.h"

#include <stdexcept>

namespace buckle::study {
namespace {

// The per-sample outputs (io/sample_outputs.h) in list order.
struct PutOutputs {
  parallel::ByteWriter& w;
  void number(const io::OutputInfo&, double v) { w.put(v); }
  void integer(const io::OutputInfo&, int v) { w.put<int32_t>(v); }
  void choice(const io::OutputInfo&, const std::string& v, io::ChoiceValues) { w.put_string(v); }
};

struct GetOutputs {
  parallel::ByteReader& r;
  void number(const io::OutputInfo&, double& v) { v = r.get<double>(); }
  void integer(const io::OutputInfo&, int& v) { v = r.get<int32_t>(); }
  void choice(const io::OutputInfo&, std::string& v, io::ChoiceValues) { v = r.get_string(); }
};

}  // namespace

void encode_outcome(parallel::ByteWriter& w, const SampleOutcome& o) {
  w.put<int64_t>(o.index);
  w.put<uint64_t>(o.seed);
  w.put_vector(o.parameters);
  w.put<uint8_t>(o.ok ? 1 : 0);
  w.put_string(o.message);
  visit_sample_outputs(o, PutOutputs{w});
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
  visit_sample_outputs(o, GetOutputs{r});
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
