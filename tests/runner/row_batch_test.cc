// Tests of engine/runner/row_batch: given rows evaluated as the plan's samples with the same
// values (every output bit for bit, wall time aside), for any thread count; a set stop flag
// leaves the rows out; wrong widths are refused.

#include "engine/runner/row_batch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/sampling/sampling.h"
#include "engine/study/study_parser.h"
#include "tests/support/sample_outputs_values.h"

namespace buckle::study {
namespace {

// A 7-node Monte Carlo on a short ramp with both evaluations; one draw of relative_std 0.8 is
// negative (an error row), so the batch also carries a failed row.
constexpr const char* kStudy = R"([model]
nodes = 7
[load]
start_N = 2000.0
end_N = 5000.0
ramp_rate_N_per_s = 4000.0
[evaluate]
mode = "both"
[sweep]
method = "monte_carlo"
samples = 6
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.8
[[sweep.parameter]]
path = "controller.q.q1_y"
distribution = "uniform"
low = 1e11
high = 1e13
)";

std::vector<std::pair<std::string, std::string>> without_time(io::SampleOutputs o) {
  o.wall_time_s = 0;
  return test::output_values(o);
}

TEST(RowBatch, EqualsThePlanSamplesWithTheSameValuesOnAnyThreadCount) {
  const StudyDefinition s = parse_study_text(kStudy, "row_batch.toml");
  const SamplePlan plan = build_plan(s.sweep, 1);
  std::vector<double> rows;
  for (long long i = 0; i < plan.samples; ++i)
    for (const double v : plan.row(i)) rows.push_back(v);
  const std::atomic<bool> stop{false};
  for (const int threads : {1, 2}) {
    const RowBatch b = evaluate_rows(s, rows, 2, threads, stop);
    ASSERT_EQ(b.outcomes.size(), 6u);
    EXPECT_FALSE(b.stopped);
    int errors = 0;
    for (long long i = 0; i < plan.samples; ++i) {
      const SampleOutcome expected = evaluate_sample(s, plan, i, false);
      const SampleOutcome& got = b.outcomes[static_cast<std::size_t>(i)];
      EXPECT_EQ(without_time(got), without_time(expected)) << "row " << i << ", " << threads << " threads";
      EXPECT_EQ(got.ok, expected.ok);
      EXPECT_EQ(got.message, expected.message);
      EXPECT_EQ(got.parameters, plan.row(i));
      errors += got.ok ? 0 : 1;
    }
    EXPECT_LT(errors, 6);
  }
}

TEST(RowBatch, AStopFlagLeavesTheRowsOutAndWidthsAreChecked) {
  const StudyDefinition s = parse_study_text(kStudy, "row_batch.toml");
  const std::vector<double> rows = {150.0, 1e12, 250.0, 2e12};
  const std::atomic<bool> stop{true};
  std::atomic<long long> done{0};
  const RowBatch b = evaluate_rows(s, rows, 2, 2, stop, &done);
  EXPECT_TRUE(b.stopped);
  EXPECT_EQ(b.evaluated, (std::vector<char>{0, 0}));
  EXPECT_EQ(done.load(), 0);
  const std::atomic<bool> go{false};
  EXPECT_THROW(evaluate_rows(s, rows, 3, 1, go), std::invalid_argument);
  EXPECT_THROW(evaluate_rows(s, {1.0, 2.0, 3.0}, 2, 1, go), std::invalid_argument);
  const RowBatch one = evaluate_rows(s, {150.0, 1e12}, 2, 1, go, &done);
  EXPECT_EQ(done.load(), 1);
  EXPECT_TRUE(one.outcomes[0].ok);
  EXPECT_TRUE(std::isfinite(one.outcomes[0].F_max_eigen_N));
}

}  // namespace
}  // namespace buckle::study
