#pragma once
// The wire format of a SampleOutcome between MPI ranks (mpi_sample_pool.h, the optimizer):
// every field, bit for bit (parallel/byte_buffer.h), traces included. Built in every
// configuration (it needs no MPI) so that the round trip is tested everywhere. The per-sample
// outputs travel by their list (io/sample_outputs.h); any other field added to SampleOutcome
// must be added here too (tests/parallel/mpi_wire_test.cc notices a changed size of the rest).

#include "engine/parallel/byte_buffer.h"
#include "engine/evaluation/sample_evaluation.h"

namespace buckle::study {

void encode_outcome(parallel::ByteWriter& out, const SampleOutcome& outcome);
SampleOutcome decode_outcome(parallel::ByteReader& in);

parallel::Bytes encode_outcome(const SampleOutcome& outcome);
SampleOutcome decode_outcome(const parallel::Bytes& bytes);  // throws if the bytes are not one outcome

}  // namespace buckle::study
