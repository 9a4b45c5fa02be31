#pragma once
// `buckle run`: every sample of a study's plan, in parallel, into one results file.
//
// Parallelism: OpenMP over samples (dynamic schedule, one sample per chunk: sample costs vary
// a lot, unstable samples stop early). Each sample's values come from its own random stream
// (sampling/sampling.h) and its evaluation is deterministic, so the rows do not depend on the thread
// count, the order of completion, sharding or resume.
//
// One writer: the HDF5 library is not thread-safe, so the workers hand finished samples to a
// single writer thread through a queue; it writes each row at the row's position, and flushes
// (io::ResultsFile commit protocol: the file is valid after every flush) every
// `flush_rows` samples or `flush_seconds`, whichever comes first. /summary (all completed rows
// again: O(n log n) in the rows done, read back from the file) is rewritten after a flush only
// when summary_due() says so,
// which keeps its share of the writer's time at most kSummaryShare however many samples a study
// has (a 10,000-sample study flushes 156 times; rewriting /summary at each costs O(n^2 log n)
// in all), and always at the last flush of a run.
//
// Failures: a sample's numerical failure (invalid drawn values, CARE failure, no equilibrium)
// is its status "error" + message; the sweep goes on. Interrupt (Ctrl-C): no new samples are
// started, the finished ones are flushed, --resume continues.
//
// Resume: the file must come from the same study text (SHA-256), the same sample count and
// the same shard; completed rows are kept and only the rest is computed.
//
// Memory: nothing per sample is held (but a Latin hypercube plan's n x P values, sampling/sampling.h)
// outside a /summary computation. Rows go to the file as they finish; the rows to compute
// are ranges (row_ranges.h); /summary and the "worst" trace selection read the file in blocks
// (io::CommittedRows), and /summary sorts a column at a time in memory while it runs (summary.h:
// up to ~80 bytes per counted row); under MPI, rank 0 makes each work item when it hands it out.
//
// Shards: shard K of N holds the samples with plan index i = K-1 (mod N), in plan order —
// round robin, so shards of a sweep whose cost grows along the plan stay balanced.
//
// Traces: `evaluate.traces` samples keep load-deflection traces: the first ones of the file
// (selection first) or, after the sweep, the ones with the lowest F_max, which are simulated
// once more with traces on (deterministic, so the rows do not change).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/results_records.h"
#include "engine/evaluation/sample_evaluation.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

// Bad run arguments against an existing file (resume of a different study, ...): exit 2.
class RunInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Whether to rewrite /summary at a flush: when the time since the last rewrite is at least
// 1 / kSummaryShare times what that rewrite took (the first flush always).
constexpr double kSummaryShare = 0.05;
bool summary_due(double seconds_since_last_summary, double last_summary_seconds);

struct RunOptions {
  std::string output;          // "" = default_output_path(study)
  int threads = 0;             // 0 = all cores
  bool resume = false;
  bool force = false;
  bool quiet = false;
  long long samples = 0;       // > 0: override of the plan's sample count (sampling/sampling.h)
  int shard_index = 1;         // K of K/N, 1-based
  int shard_count = 1;
  int flush_rows = 64;
  double flush_seconds = 10.0;
  std::string buckle_version = "unknown";
  std::string git_commit = "unknown";
  // Test hook: stop (as if interrupted) once this many samples are written (0 = never).
  long long stop_after = 0;
};

struct RunReport {
  std::string output;
  long long samples_in_file = 0;
  long long already_done = 0;   // completed rows found on resume
  long long computed = 0;       // samples evaluated by this run
  long long failed = 0;         // rows with status "error" in the file
  bool interrupted = false;
  double wall_time_s = 0;
  io::SummaryData summary;      // of the file's committed rows at the end (its /summary)
  std::vector<std::string> parameter_names;  // the file's varied parameters (summary's Spearman order)
};

RunReport run_study(const StudyDefinition& study, const RunOptions& options);

// One evaluated sample as a complete results file of kind "single" (what `buckle simulate -o`
// writes): root, /nominal, the row, its traces and /summary. Refuses an existing file unless
// options.force.
void write_single_result(const StudyDefinition& study, const SampleOutcome& outcome, const RunOptions& options);

// study.output if set, else results/<study file stem>.h5 (results/<study name>.h5 without file).
std::string default_output_path(const StudyDefinition& study);

// The outputs a sobol sweep's /summary/sobol holds indices of: those the study evaluates
// (F_max_N with a ramp, F_max_eigen_N with eigen, F_adm_passive_N with the passive ramp).
std::vector<std::string> sobol_quantities(const StudyDefinition& study);

// The rows of shard K of N: `rows` of them, row p holding plan index K - 1 + p N.
struct ShardRows {
  int64_t rows = 0;
  io::SampleIndexRule index;
};
ShardRows shard_rows(long long samples, int shard_index, int shard_count);

// `buckle run --dry-run`: the plan in words, with a time estimate from evaluating one sample.
std::string describe_plan(const StudyDefinition& study, const RunOptions& options, bool time_one_sample);

}  // namespace buckle::study
