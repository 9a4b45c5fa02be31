#pragma once
// `buckle optimize` over MPI ranks (MPI build only; optimize/optimizer.cc hooks it in when
// parallel::active()). Rank 0 runs NLopt, the results file and the history; a robust
// objective's inner Monte Carlo (and the fresh-sample confirmation at the end) is split over
// all ranks, rank 0 included: rank r evaluates the inner samples i = r, r + P, r + 2P, ... with
// its OpenMP threads. Per evaluation:
//
//   rank 0 -> all   command {evaluate | confirm | stop} and the design's values   (broadcast)
//   all -> rank 0   each rank's (i, value, error) or (i, encoded SampleOutcome)   (gather)
//
// The other ranks loop on the command until stop. Every inner value is computed exactly as in
// one process (same common random numbers, deterministic evaluation, doubles sent bit for
// bit), and rank 0 assembles them in index order, so the history equals the one-process run.
// The waits are polite (mpi_session.h): a rank waiting for the next design sleeps.

#ifdef BUCKLE_WITH_MPI

#include <cstdint>
#include <vector>

#include "engine/parallel/byte_buffer.h"

namespace buckle::study::mpi {

enum class DesignCommand : int64_t { evaluate = 1, confirm = 2, stop = 3 };

// Rank 0.
void send_design_command(DesignCommand command, const std::vector<double>& values);
// Ranks > 0: the next command and its values.
DesignCommand receive_design_command(std::vector<double>& values);

// Every rank passes its bytes; rank 0 gets every rank's in rank order (the others get {}).
std::vector<parallel::Bytes> gather_bytes(const parallel::Bytes& mine);

// The indices i < n of this rank's share: i = rank, rank + size, ...
std::vector<long long> share_of_rank(long long n);

}  // namespace buckle::study::mpi

#endif  // BUCKLE_WITH_MPI
