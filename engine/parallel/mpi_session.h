#pragma once
// The MPI job this process belongs to, if any.
//
// buckle uses MPI only when it was built with -DBUCKLE_WITH_MPI=ON *and* started as one of
// several processes of an MPI job (mpirun / mpiexec / srun with more than one task). In every
// other case initialize() does not touch MPI, and active() = false, rank() = 0, size() = 1:
// the binary then behaves exactly as one built without MPI.
//
// "Started by an MPI launcher with P > 1 processes" is read from the launcher's environment
// before MPI_Init (so that a plain `buckle run` never initialises MPI): OMPI_COMM_WORLD_SIZE
// (Open MPI's mpirun), PMI_SIZE (MPICH / Intel MPI hydra, srun --mpi=pmi2), PMIX_SIZE,
// and SLURM_STEP_NUM_TASKS when PMIX_RANK is set (srun --mpi=pmix). BUCKLE_MPI=0 ignores them
// (every process runs alone), BUCKLE_MPI=1 initialises MPI in any case.
//
// Threads: MPI_THREAD_FUNNELED. Only the thread that called initialize() (main) makes MPI
// calls; buckle's compute threads (OpenMP) and the HDF5 writer thread never do.
//
// Waiting: Open MPI's blocking calls spin a core at 100 %. buckle's waits poll with a short
// sleep instead (Backoff, mpi_messages.h), so a rank that waits leaves its core to the ranks and
// threads that compute (rank 0 computes too; on a 2-core machine 2 ranks x 1 thread use both).

#include <cstdint>
#include <stdexcept>
#include <string>

namespace buckle::parallel {

// Another rank failed before the work started; that rank reports the error (exit code agreed
// in finalize()). Thrown on the ranks that did nothing wrong; main() turns it into a silent exit.
class PeerFailed : public std::runtime_error {
 public:
  PeerFailed() : std::runtime_error("another MPI rank failed") {}
};

// Built with -DBUCKLE_WITH_MPI=ON.
bool compiled_with_mpi();

// The process count an MPI launcher announces in the environment (see above); 1 if none.
int launch_size_from_environment();

// Call once from main() before anything else. Initialises MPI (MPI_THREAD_FUNNELED) if this is
// an MPI build started as one of several processes. Returns an error message (empty: fine):
// a build without MPI started as one of several MPI processes would run the whole study in
// every process, so that is refused.
std::string initialize(int* argc, char*** argv);

bool active();  // MPI initialised and more than one rank
int rank();     // 0 without MPI
int size();     // 1 without MPI

// Call once from main() at the end, on every rank: the exit code of the job is the largest of
// the ranks' codes (rank 0 reports the outcome; the others return 0 unless they failed
// themselves), then MPI_Finalize. Without MPI returns exit_code.
int finalize(int exit_code);

// Setup agreement. Rank 0 prepares the run (opens / creates the results file) while the other
// ranks wait in wait_for_setup(); rank 0 then calls announce_setup(true), or
// announce_setup(false) if it failed (SetupGate does that on destruction during an exception).
// wait_for_setup() throws PeerFailed when rank 0 failed, else returns the `value` rank 0
// announced with it (the batch runner's plan size, which rank 0 may read from the file it
// resumes). No-ops without active() (wait_for_setup returns 0).
void announce_setup(bool ok, int64_t value = 0);
int64_t wait_for_setup();

class SetupGate {
 public:
  SetupGate() = default;
  SetupGate(const SetupGate&) = delete;
  SetupGate& operator=(const SetupGate&) = delete;
  ~SetupGate() {
    if (!done_) announce_setup(false);
  }
  void open(int64_t value = 0) {
    done_ = true;
    announce_setup(true, value);
  }

 private:
  bool done_ = false;
};

}  // namespace buckle::parallel
