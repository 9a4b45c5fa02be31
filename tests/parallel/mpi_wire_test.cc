// The wire format of a SampleOutcome between MPI ranks (engine/parallel/mpi_wire.h): every field
// survives bit for bit, traces included; a truncated message is refused. Built and run in
// every configuration (the encoding needs no MPI).

#include "engine/parallel/mpi_wire.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "tests/support/sample_outputs_values.h"

namespace buckle::study {
namespace {

uint64_t bits(double x) { return std::bit_cast<uint64_t>(x); }

SampleOutcome example() {
  SampleOutcome o;
  o.index = 1234567890123LL;
  o.seed = 0xfedcba9876543210ULL;
  o.parameters = {1.5, -0.0, std::numeric_limits<double>::infinity(), std::nan("0x7")};
  o.ok = false;
  o.message = std::string("CARE failed: ü \0 inside", 24);
  o.F_cr_N = 3206.2080001;
  o.F_cr_reduced_N = NAN;
  o.F_max_N = 4006.125;
  o.F_max_eigen_N = -NAN;
  o.F_adm_passive_N = 2860.3;
  o.ramp_outcome = "deflection_limit_reached";
  o.eigen_outcome = "found";
  o.unstable_frequency_Hz = 19.25;
  o.unstable_growth_rate_per_s = 1e-300;
  o.unstable_mode = -3;
  o.wall_time_s = 0.125;
  o.ramp_steps = 42;
  o.passive_outcome = "held";
  Trace t;
  t.kind = "passive";
  t.t_s = {0.0, 0.1};
  t.F_x_N = {2000.0, 2100.0};
  t.v_c_m = {1e-5, NAN};
  t.w_c_m = {-1e-5, 0.0};
  t.u_N = {{1, 2, 3, 4}, {5, 6, 7, 8}};
  t.strain = {{1e-6, 2e-6, 3e-6, 4e-6}, {0, 0, 0, std::nan("0x9")}};
  o.traces.push_back(t);
  t.kind = "controlled";
  t.t_s = {};
  t.F_x_N = {};
  t.v_c_m = {};
  t.w_c_m = {};
  t.u_N = {};
  t.strain = {};
  o.traces.push_back(t);
  return o;
}

void expect_same(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(bits(a[k]), bits(b[k])) << k;
}

void expect_same(const std::vector<std::array<double, 4>>& a, const std::vector<std::array<double, 4>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k)
    for (int j = 0; j < 4; ++j) EXPECT_EQ(bits(a[k][j]), bits(b[k][j])) << k << "," << j;
}

TEST(MpiWire, EveryFieldSurvivesBitForBit) {
  const SampleOutcome a = example();
  const SampleOutcome b = decode_outcome(encode_outcome(a));
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.seed, b.seed);
  expect_same(a.parameters, b.parameters);
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(test::output_values(a), test::output_values(b));  // every per-sample output, bit for bit
  EXPECT_EQ(a.ramp_steps, b.ramp_steps);
  EXPECT_EQ(a.passive_outcome, b.passive_outcome);
  ASSERT_EQ(a.traces.size(), b.traces.size());
  for (size_t k = 0; k < a.traces.size(); ++k) {
    EXPECT_EQ(a.traces[k].kind, b.traces[k].kind);
    expect_same(a.traces[k].t_s, b.traces[k].t_s);
    expect_same(a.traces[k].F_x_N, b.traces[k].F_x_N);
    expect_same(a.traces[k].v_c_m, b.traces[k].v_c_m);
    expect_same(a.traces[k].w_c_m, b.traces[k].w_c_m);
    expect_same(a.traces[k].u_N, b.traces[k].u_N);
    expect_same(a.traces[k].strain, b.traces[k].strain);
  }
}

// Each output of the list (io/sample_outputs.h) with a value of its own crosses the wire.
TEST(MpiWire, EveryOutputOfTheListCrossesTheWire) {
  SampleOutcome a = example();
  test::set_distinct_outputs(a, 5);
  const SampleOutcome b = decode_outcome(encode_outcome(a));
  EXPECT_EQ(test::output_values(b), test::output_values(test::distinct_outputs<io::SampleOutputs>(5)));
}

TEST(MpiWire, ConsecutiveOutcomesInOneMessage) {
  parallel::ByteWriter w;
  SampleOutcome a = example(), b = example();
  b.index = 7;
  b.traces.clear();
  w.put<int64_t>(99);
  encode_outcome(w, a);
  encode_outcome(w, b);
  const parallel::Bytes bytes = w.take();
  parallel::ByteReader r(bytes);
  EXPECT_EQ(r.get<int64_t>(), 99);
  EXPECT_EQ(decode_outcome(r).index, a.index);
  EXPECT_EQ(decode_outcome(r).index, 7);
  EXPECT_TRUE(r.at_end());
}

TEST(MpiWire, TruncatedOrLongerMessagesAreRefused) {
  parallel::Bytes bytes = encode_outcome(example());
  parallel::Bytes cut(bytes.begin(), bytes.end() - 1);
  EXPECT_THROW(decode_outcome(cut), std::runtime_error);
  bytes.push_back(0);
  EXPECT_THROW(decode_outcome(bytes), std::runtime_error);
  // 8 bytes of index, then a vector "length" of 2^64-1 and 8 more bytes
  const parallel::Bytes huge_length(24, static_cast<char>(0xff));
  EXPECT_THROW(decode_outcome(huge_length), std::runtime_error);
}

// A tripwire: SampleOutcome beside its outputs (which travel by their list) changed size, so a
// field was probably added or removed. Add it to encode_outcome / decode_outcome
// (engine/parallel/mpi_wire.cc) and to the test above, then update the size here (GCC 12 /
// libstdc++ on x86-64, the project's toolchain). `failure` (an exception_ptr, 8 bytes) stays
// in its process: a one-sample command rethrows it, a sweep stores the message.
TEST(MpiWire, SampleOutcomeHasTheFieldsTheWireFormatKnows) {
  EXPECT_EQ(sizeof(SampleOutcome) - sizeof(io::SampleOutputs), 152u)
      << "SampleOutcome changed: update engine/parallel/mpi_wire.cc";
  EXPECT_EQ(sizeof(Trace), 176u) << "Trace changed: update engine/parallel/mpi_wire.cc";
}

}  // namespace
}  // namespace buckle::study
