// Tests of engine/runner/batch_runner (run_study, in process): the results file does not depend
// on the thread count, on an interruption followed by --resume, or on sharding; failed samples
// become error rows and the sweep goes on.
//
// Determinism is checked on the stored bytes of every dataset and attribute of the files
// (tests/support/results_compare.h), except the two wall-clock quantities /samples/wall_time_s and
// the root attribute created_utc. The study is small and cheap on purpose (7 nodes, a short load
// ramp 2000 -> 4000 N at 4000 N/s, ramp + frozen-load boundary, 14 samples): the physics is not
// the point here, every code path of a sample is (passive and controlled ramps with traces, the
// stability boundary, failing samples).

#include "engine/runner/batch_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"
#include "tests/support/results_compare.h"
#include "tests/support/temp_dir.h"

namespace buckle::study {
namespace {

namespace fs = std::filesystem;
using test::TempDir;


// A normal distribution with a large relative spread on a rotational stiffness: about one
// sample in ten draws a negative stiffness, which the model refuses (an error row).
const char* kStudy = R"(
[study]
name = "batch_test"
seed = 11
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 4000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "monte_carlo"
samples = 14
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.8
[[sweep.parameter]]
path = "imperfection.force_N"
distribution = "lognormal"
relative_std = 0.5
[evaluate]
mode = "both"
passive = true
traces = 2
)";

RunOptions options(const std::string& path, int threads) {
  RunOptions o;
  o.output = path;
  o.threads = threads;
  o.quiet = true;
  return o;
}

// Two rows are the same sample result: every field bit for bit except the wall time.
void expect_same_row(const io::SampleRow& a, const io::SampleRow& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.seed, b.seed);
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (size_t j = 0; j < a.parameters.size(); ++j)
    EXPECT_EQ(std::bit_cast<uint64_t>(a.parameters[j]), std::bit_cast<uint64_t>(b.parameters[j]));
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  for (auto [x, y] : {std::pair{a.F_max_N, b.F_max_N}, {a.F_max_over_F_cr, b.F_max_over_F_cr},
                      {a.F_max_eigen_N, b.F_max_eigen_N}, {a.F_adm_passive_N, b.F_adm_passive_N},
                      {a.F_cr_N, b.F_cr_N}, {a.F_cr_reduced_N, b.F_cr_reduced_N},
                      {a.unstable_frequency_Hz, b.unstable_frequency_Hz},
                      {a.unstable_growth_rate_per_s, b.unstable_growth_rate_per_s}})
    EXPECT_EQ(std::bit_cast<uint64_t>(x), std::bit_cast<uint64_t>(y)) << "row " << a.index << ": " << x << " vs " << y;
  EXPECT_EQ(a.ramp_outcome, b.ramp_outcome);
  EXPECT_EQ(a.eigen_outcome, b.eigen_outcome);
  EXPECT_EQ(a.unstable_mode, b.unstable_mode);
}

class BatchRunner : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    study_ = new StudyDefinition(parse_study_text(kStudy, "batch_test.toml"));
    serial_ = dir_->file("serial.h5");
    report_ = run_study(*study_, options(serial_, 1));
  }
  static void TearDownTestSuite() {
    delete study_;
    delete dir_;
  }
  static TempDir* dir_;
  static StudyDefinition* study_;
  static std::string serial_;
  static RunReport report_;
};
TempDir* BatchRunner::dir_ = nullptr;
StudyDefinition* BatchRunner::study_ = nullptr;
std::string BatchRunner::serial_;
RunReport BatchRunner::report_;

TEST_F(BatchRunner, SerialRunWritesAValidCompleteFileWithErrorRows) {
  EXPECT_EQ(report_.samples_in_file, 14);
  EXPECT_EQ(report_.computed, 14);
  EXPECT_FALSE(report_.interrupted);
  const io::CheckReport check = io::check_results_file(serial_);
  EXPECT_TRUE(check.ok()) << ::testing::PrintToString(check.problems);

  const io::ResultsFile f = io::ResultsFile::open_existing(serial_, false);
  EXPECT_EQ(f.completed(), std::vector<uint8_t>(14, 1));
  int errors = 0, ok = 0;
  for (int64_t p = 0; p < 14; ++p) {
    const io::SampleRow r = f.read_row(p);
    EXPECT_EQ(r.index, p);
    if (r.status == "error") {
      ++errors;
      // The drawn stiffness is negative: the message names the key and the row keeps it.
      EXPECT_LT(r.parameters[0], 0.0) << r.message;
      EXPECT_NE(r.message.find("model.support_A.k_r_y"), std::string::npos) << r.message;
      EXPECT_TRUE(std::isnan(r.F_max_N));
    } else {
      ++ok;
      EXPECT_EQ(r.status, "ok");
      EXPECT_GE(r.parameters[0], 0.0);
      EXPECT_TRUE(std::isfinite(r.F_cr_N));
      EXPECT_TRUE(std::isfinite(r.F_max_N));        // ramp
      EXPECT_TRUE(std::isfinite(r.F_max_eigen_N));  // boundary (mode both)
      EXPECT_NE(r.ramp_outcome, "");
      EXPECT_NE(r.eigen_outcome, "");
    }
  }
  // The seed is chosen so that both kinds occur (otherwise the determinism tests below would
  // not cover error rows): a precondition of the study, not of the code.
  ASSERT_GT(errors, 0);
  ASSERT_GT(ok, 0);
  EXPECT_EQ(report_.failed, errors);
  const io::SummaryData s = f.read_summary();
  EXPECT_EQ(s.n_completed, 14);
  EXPECT_EQ(s.n_error, errors);
  EXPECT_EQ(s.n_ok, ok);
  // Traces of the first two samples in plan order (selection "first"), passive and controlled.
  int used = 0;
  for (int slot = 0; slot < f.layout().n_trace_slots; ++slot) {
    const io::TraceData t = f.read_trace(slot);
    if (t.sample_index < 0) continue;
    ++used;
    EXPECT_LT(t.sample_index, 2);
    EXPECT_FALSE(t.t_s.empty());
  }
  const int traced_ok = (f.read_row(0).status == "ok") + (f.read_row(1).status == "ok");
  EXPECT_EQ(used, 2 * traced_ok);
}

// The comparison sees a difference where there is one (else the tests below prove nothing),
// and both excluded objects exist (an exclusion with a typo would hide nothing).
TEST_F(BatchRunner, ComparisonDetectsADifferentStudy) {
  StudyDefinition other = parse_study_text(std::string(kStudy) + "\n", "batch_test.toml");
  other.study.seed = 12;
  const std::string path = dir_->file("other_seed.h5");
  run_study(other, options(path, 2));
  const std::vector<std::string> d = test::stored_differences(serial_, path, test::wall_clock_objects());
  EXPECT_FALSE(d.empty());
  const test::StoredContents c = test::read_stored_contents(serial_);
  EXPECT_TRUE(c.count("/samples/wall_time_s"));  // the excluded objects of a sweep's file
  EXPECT_TRUE(c.count("/@created_utc"));
  EXPECT_TRUE(c.count("/samples/F_max_N"));
  EXPECT_TRUE(c.count("/nominal/gain_schedule/K"));
  EXPECT_TRUE(c.count("/summary/F_max_N/quantiles"));
  EXPECT_TRUE(c.count("/traces/000/v_c_m"));
  EXPECT_TRUE(c.count("/@study_hash"));
}

TEST_F(BatchRunner, TwoThreadsGiveTheSameBytesAsOne) {
  const std::string path = dir_->file("threads2.h5");
  const RunReport r = run_study(*study_, options(path, 2));
  EXPECT_EQ(r.failed, report_.failed);
  EXPECT_EQ(test::differences_text(serial_, path), "");
}

// RunOptions::stop_after stops the run as an interrupt would (after at least that many written
// samples; samples already in progress are finished and written too); --resume then computes
// only the rest, here with a different thread count.
TEST_F(BatchRunner, InterruptedThenResumedGivesTheSameBytes) {
  for (long long stop : {1LL, 6LL}) {
    SCOPED_TRACE("stop after " + std::to_string(stop));
    const std::string path = dir_->file("resumed_" + std::to_string(stop) + ".h5");
    RunOptions first = options(path, 2);
    first.stop_after = stop;
    const RunReport a = run_study(*study_, first);
    EXPECT_TRUE(a.interrupted);
    EXPECT_GE(a.computed, stop);
    EXPECT_LT(a.computed, 14);
    EXPECT_TRUE(io::check_results_file(path).ok());
    {
      const io::ResultsFile f = io::ResultsFile::open_existing(path, false);
      const auto done = f.completed();
      EXPECT_EQ(std::count(done.begin(), done.end(), 1), a.computed);  // every written row committed
    }
    RunOptions again = options(path, 1);
    again.resume = true;
    const RunReport b = run_study(*study_, again);
    EXPECT_FALSE(b.interrupted);
    EXPECT_EQ(b.already_done, a.computed);
    EXPECT_EQ(b.computed, 14 - a.computed);
    EXPECT_EQ(b.failed, report_.failed);
    EXPECT_EQ(test::differences_text(serial_, path), "");
  }
}

// Shard K of N holds plan indices K-1, K-1+N, ...; each row equals the full run's row of the
// same index, and each used trace slot the full run's slot of the same sample and kind.
TEST_F(BatchRunner, ShardsHoldTheFullRunsRows) {
  const io::ResultsFile full = io::ResultsFile::open_existing(serial_, false);
  long long rows = 0;
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE("shard " + std::to_string(k) + "/3");
    const std::string path = dir_->file("shard" + std::to_string(k) + ".h5");
    RunOptions o = options(path, 2);
    o.shard_index = k;
    o.shard_count = 3;
    run_study(*study_, o);
    EXPECT_TRUE(io::check_results_file(path).ok());
    const io::ResultsFile f = io::ResultsFile::open_existing(path, false);
    std::vector<int64_t> expected;
    for (int64_t i = k - 1; i < 14; i += 3) expected.push_back(i);
    EXPECT_EQ(f.sample_indices(), expected);
    for (int64_t p = 0; p < f.layout().n_samples_in_file; ++p) {
      const io::SampleRow r = f.read_row(p);
      EXPECT_EQ(r.index, k - 1 + 3 * p);
      expect_same_row(r, full.read_row(r.index));
      ++rows;
    }
    for (int slot = 0; slot < f.layout().n_trace_slots; ++slot) {
      const io::TraceData t = f.read_trace(slot);
      if (t.sample_index < 0) continue;
      bool found = false;
      for (int s = 0; s < full.layout().n_trace_slots; ++s) {
        const io::TraceData u = full.read_trace(s);
        if (u.sample_index != t.sample_index || u.kind != t.kind) continue;
        found = true;
        EXPECT_EQ(t.t_s, u.t_s);
        EXPECT_EQ(t.v_c_m, u.v_c_m);
        EXPECT_EQ(t.w_c_m, u.w_c_m);
        EXPECT_EQ(t.u_N, u.u_N);
      }
      EXPECT_TRUE(found) << "sample " << t.sample_index << " " << t.kind << " is not traced in the full run";
    }
  }
  EXPECT_EQ(rows, 14);
}

// Every plan index in exactly one shard, round robin, compared with a direct enumeration.
TEST(ShardRows, RoundRobinOverThePlan) {
  for (long long samples : {0LL, 1LL, 2LL, 5LL, 10LL, 11LL})
    for (int N = 1; N <= 4; ++N)
      for (int K = 1; K <= N; ++K) {
        std::vector<int64_t> expected;
        for (long long i = K - 1; i < samples; i += N) expected.push_back(i);
        const ShardRows s = shard_rows(samples, K, N);
        std::vector<int64_t> got;
        for (int64_t p = 0; p < s.rows; ++p) got.push_back(s.index.at(p));
        EXPECT_EQ(got, expected) << samples << " samples, shard " << K << "/" << N;
      }
  const ShardRows s = shard_rows(10, 3, 3);
  EXPECT_EQ(s.rows, 3);
  EXPECT_EQ(s.index.at(2), 8);
}

// /summary at a flush only while its rewrites take at most kSummaryShare (5 %) of the time
// between them; the first flush always rewrites it (the last one does too: the run's end,
// tested by the complete files above).
TEST(SummaryRewrite, TakesAtMostAShareOfTheWritersTime) {
  EXPECT_DOUBLE_EQ(kSummaryShare, 0.05);
  EXPECT_TRUE(summary_due(0.0, -1.0));   // none written yet
  EXPECT_TRUE(summary_due(2.0, 0.1));    // 0.1 s is 5 % of 2 s
  EXPECT_FALSE(summary_due(1.99, 0.1));
  EXPECT_FALSE(summary_due(0.0, 1e-6));
  EXPECT_TRUE(summary_due(0.0, 0.0));    // a free summary: at every flush
}

// A sample with an invalid value: the bad sample is an error row naming the key, the others run.
// (The parser refuses a grid value that is invalid alone; it is set after parsing here, as a
// Monte Carlo draw or a combination of axes reaches the same check.)
TEST(BatchRunnerFailures, InvalidGridValueIsAnErrorRowAndTheSweepGoesOn) {
  StudyDefinition s = parse_study_text(
      "[model]\nnodes = 7\n[load]\nstart_N = 2000.0\nend_N = 2500.0\nramp_rate_N_per_s = 5000.0\n"
      "[controller]\nkind = \"none\"\n[evaluate]\nmode = \"eigen\"\n"
      "[sweep]\nmethod = \"grid\"\n[[sweep.parameter]]\npath = \"model.support_B.k_l_z\"\n"
      "values = [30e6, 25e6, 20e6]\n",
      "grid_fail.toml");
  s.sweep.parameters.at(0).values[1] = -1e6;
  TempDir dir;
  const RunReport r = run_study(s, options(dir.file("g.h5"), 2));
  EXPECT_EQ(r.failed, 1);
  const io::ResultsFile f = io::ResultsFile::open_existing(dir.file("g.h5"), false);
  EXPECT_EQ(f.read_row(0).status, "ok");
  EXPECT_EQ(f.read_row(2).status, "ok");
  const io::SampleRow bad = f.read_row(1);
  EXPECT_EQ(bad.status, "error");
  EXPECT_NE(bad.message.find("model.support_B.k_l_z"), std::string::npos) << bad.message;
  EXPECT_NE(bad.message.find("-1e+06"), std::string::npos) << bad.message;
}

}  // namespace
}  // namespace buckle::study
