#pragma once
// `buckle merge OUT.h5 IN.h5...`: the shards of one study (buckle run --shard K/N) joined into
// one results file that equals the file of a single run of the whole study.
//
// Checks, each a MergeInputError (exit 2) naming the files: every part passes check-results
// (io/check_results.h; its first problem is reported), every part is a results file of
// the same study (root study_hash, n_samples, shard_count, evaluate, parameter names and
// units, trace capacity); every shard 1..N is given exactly once ("shard 2/3 missing",
// "shard 1/3 given twice (a.h5, b.h5)"); each part holds exactly its shard's samples
// (/samples/index, so every sample is covered once); every row is completed ("b.h5: 4 of 10
// rows not completed, finish it with buckle run STUDY --shard 2/3 --resume -o b.h5"); with
// trace selection "worst" the part has traced its samples. All problems are reported at once.
//
// The merged file: the study's kind, shard 1/1, every row at its global position (row i =
// sample i), /nominal and the root attributes of shard 1's part (created_utc new), /summary
// recomputed from all rows in index order (io/summary.h, as a single run does at its end),
// and the traces a single run keeps: selection "first" the slots of the samples with index <
// traces, in index order; "worst" the `traces` lowest F_max (ramp, else eigen) among the ok
// rows, ties by index — the batch runner's rule — copied from the parts that traced them (a
// sample among the worst of all is among the worst of its shard). So /samples (but
// wall_time_s, a measurement), /summary, /traces and /nominal equal a single-process run bit
// for bit. The file is written under a temporary name and renamed into place at the end; an
// existing OUT is replaced only with force, never when it is one of the inputs.

#include <string>
#include <vector>

#include "engine/runner/batch_runner.h"

namespace buckle::study {

class MergeInputError : public RunInputError {
 public:
  using RunInputError::RunInputError;
};

struct MergeOptions {
  bool force = false;
};

struct MergeReport {
  std::string output;
  std::string study_name;
  int parts = 0;
  long long samples = 0;
  long long failed = 0;         // rows with status "error"
  int trace_slots_used = 0;
  std::vector<std::string> warnings;  // e.g. parts written by different buckle builds
};

MergeReport merge_results(const std::string& output, const std::vector<std::string>& inputs,
                          const MergeOptions& options);

}  // namespace buckle::study
