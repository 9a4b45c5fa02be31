#include "engine/parallel/mpi_design_group.h"

#ifdef BUCKLE_WITH_MPI

#include <mpi.h>

#include "engine/parallel/mpi_messages.h"
#include "engine/parallel/mpi_session.h"

namespace buckle::study::mpi {

void send_design_command(DesignCommand command, const std::vector<double>& values) {
  int64_t header[2] = {static_cast<int64_t>(command), static_cast<int64_t>(values.size())};
  MPI_Request r;
  MPI_Ibcast(header, 2, MPI_INT64_T, 0, parallel::communicator(), &r);
  parallel::wait_politely(&r);
  if (values.empty()) return;
  std::vector<double> copy = values;
  MPI_Ibcast(copy.data(), static_cast<int>(copy.size()), MPI_DOUBLE, 0, parallel::communicator(), &r);
  parallel::wait_politely(&r);
}

DesignCommand receive_design_command(std::vector<double>& values) {
  int64_t header[2] = {0, 0};
  MPI_Request r;
  MPI_Ibcast(header, 2, MPI_INT64_T, 0, parallel::communicator(), &r);
  parallel::wait_politely(&r);
  values.assign(static_cast<size_t>(header[1]), 0.0);
  if (!values.empty()) {
    MPI_Ibcast(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, 0, parallel::communicator(), &r);
    parallel::wait_politely(&r);
  }
  return static_cast<DesignCommand>(header[0]);
}

std::vector<parallel::Bytes> gather_bytes(const parallel::Bytes& mine) {
  const int ranks = parallel::size(), me = parallel::rank();
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(me == 0 ? static_cast<size_t>(ranks) : 0);
  MPI_Request r;
  MPI_Igather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, parallel::communicator(), &r);
  parallel::wait_politely(&r);
  std::vector<int> displacements(counts.size(), 0);
  int total = 0;
  for (size_t k = 0; k < counts.size(); ++k) {
    displacements[k] = total;
    total += counts[k];
  }
  parallel::Bytes all(static_cast<size_t>(total));
  MPI_Igatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), displacements.data(), MPI_BYTE, 0,
               parallel::communicator(), &r);
  parallel::wait_politely(&r);
  std::vector<parallel::Bytes> out;
  for (size_t k = 0; k < counts.size(); ++k)
    out.emplace_back(all.begin() + displacements[k], all.begin() + displacements[k] + counts[k]);
  return out;
}

std::vector<long long> share_of_rank(long long n) {
  std::vector<long long> v;
  for (long long i = parallel::rank(); i < n; i += parallel::size()) v.push_back(i);
  return v;
}

}  // namespace buckle::study::mpi

#endif  // BUCKLE_WITH_MPI
