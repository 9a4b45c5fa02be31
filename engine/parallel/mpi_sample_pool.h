#pragma once
// `buckle run` over MPI ranks (MPI build only; runner/batch_runner.cc hooks it in when
// parallel::active()). Dynamic scheduling: sample costs differ a lot (unstable samples stop
// early), so the ranks fetch work in small batches as they go.
//
// Rank 0 owns the results file and its single writer thread (runner/batch_runner.cc, unchanged) and
// computes as well: SampleCoordinator::run() starts rank 0's own OpenMP team (--threads) on a
// compute thread, which takes one sample at a time from the shared list, while the main thread
// (the only one that calls MPI) serves the other ranks:
//
//   worker -> 0   REQUEST  {wanted}                 when fewer than `threads` samples are queued
//   0 -> worker   WORK     {index, keep_traces}...  a batch: min(wanted, remaining / ranks), >= 1
//   worker -> 0   RESULT   one encoded SampleOutcome (mpi_wire.h), as soon as it is done
//   worker -> 0   DROPPED  {index}...               queued samples it will not start (Ctrl-C)
//   0 -> worker   FINISH                            after the last phase
//   worker -> 0   BYE                               last message of the worker
//
// A request that finds no work is parked until the next phase has work (the worst-trace
// re-simulation after the sweep is a second phase over the same ranks) or FINISH. A worker
// has at most one request in flight and at most 2 x threads samples (queued + running). Each
// handed-out sample comes back exactly once (RESULT or DROPPED), so run() knows when a phase is
// complete. Stop (Ctrl-C, a writer error, the stop_after test hook): no new samples are handed
// out, the ones in flight are awaited and written, the rest stays pending for --resume.
//
// The rows do not depend on which rank computed them: evaluate_sample is deterministic and
// the outcome travels bit for bit, so the file equals the single-process file (wall times
// excepted). A rank that dies takes the job down (mpirun); the file is valid up to its last
// flush (io/results_file.h) and `buckle run --resume` completes it, with or without mpirun.

#ifdef BUCKLE_WITH_MPI

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/evaluation/sample_evaluation.h"

namespace buckle::study::mpi {

struct WorkItem {
  int64_t index = 0;         // plan index of the sample
  bool keep_traces = false;
  int64_t slot = 0;          // the caller's tag (row position, trace group); stays on rank 0
};

// Evaluates one sample (any thread; the same function on every rank).
using Evaluate = std::function<SampleOutcome(int64_t index, bool keep_traces)>;
// Receives a finished sample on rank 0 (from rank 0's compute threads and from its main thread).
using Deliver = std::function<void(const WorkItem&, SampleOutcome&&)>;
using ShouldStop = std::function<bool()>;

// Rank 0.
class SampleCoordinator {
 public:
  SampleCoordinator(int threads, Evaluate evaluate);
  SampleCoordinator(const SampleCoordinator&) = delete;
  SampleCoordinator& operator=(const SampleCoordinator&) = delete;
  ~SampleCoordinator();  // finish()

  // Evaluates the items over all ranks. Returns when every item was delivered, or, once
  // should_stop() is true, when nothing is in flight any more. Returns the number of items
  // that were not delivered (not started because of a stop, or dropped by a worker).
  long long run(const std::vector<WorkItem>& items, const Deliver& deliver, const ShouldStop& should_stop);
  // The same for items item(0) .. item(count - 1), made when handed out (nothing per item is
  // held but those in flight).
  long long run(int64_t count, const std::function<WorkItem(int64_t)>& item, const Deliver& deliver,
                const ShouldStop& should_stop);

  // Releases the workers (they return from serve_samples). Idempotent.
  void finish();

 private:
  int threads_;
  Evaluate evaluate_;
  std::vector<long long> parked_;  // per rank: wanted count of a parked request, 0 = none
  bool finished_ = false;
};

// Ranks > 0: evaluates what rank 0 sends until FINISH. Once should_stop() is true (this rank's
// Ctrl-C), it asks for no more work and drops what it has queued but not started.
void serve_samples(int threads, const Evaluate& evaluate, const ShouldStop& should_stop);

}  // namespace buckle::study::mpi

#endif  // BUCKLE_WITH_MPI
