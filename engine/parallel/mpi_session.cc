#include "engine/parallel/mpi_session.h"

#include <cstdlib>
#include <string>

#ifdef BUCKLE_WITH_MPI
#include <mpi.h>

#include <chrono>
#include <thread>

#include "engine/parallel/mpi_messages.h"
#endif

namespace buckle::parallel {
namespace {

int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return end && *end == '\0' && x > 0 && x < 1'000'000'000 ? static_cast<int>(x) : 0;
}

#ifdef BUCKLE_WITH_MPI
struct Session {
  bool initialized = false;
  int rank = 0;
  int size = 1;
  MPI_Comm comm = MPI_COMM_NULL;
};
Session& session() {
  static Session s;
  return s;
}
#endif

}  // namespace

bool compiled_with_mpi() {
#ifdef BUCKLE_WITH_MPI
  return true;
#else
  return false;
#endif
}

int launch_size_from_environment() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const int n = env_int(name)) return n;
  if (std::getenv("PMIX_RANK"))
    if (const int n = env_int("SLURM_STEP_NUM_TASKS")) return n;
  return 1;
}

std::string initialize(int* argc, char*** argv) {
  const char* force = std::getenv("BUCKLE_MPI");
  const std::string mode = force ? force : "";
  if (mode == "0") return "";
  const int launched = launch_size_from_environment();
#ifdef BUCKLE_WITH_MPI
  if (mode != "1" && launched <= 1) return "";
  Session& s = session();
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  s.initialized = true;
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    s.initialized = false;
    return "the MPI library does not provide MPI_THREAD_FUNNELED, which buckle needs";
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &s.comm);
  MPI_Comm_rank(s.comm, &s.rank);
  MPI_Comm_size(s.comm, &s.size);
  return "";
#else
  (void)argc;
  (void)argv;
  if (launched > 1)
    return "this buckle was built without MPI but started as one of " + std::to_string(launched) +
           " MPI processes, each of which would run the whole command; rebuild with -DBUCKLE_WITH_MPI=ON "
           "or start one process (BUCKLE_MPI=0 runs every process alone)";
  return "";
#endif
}

#ifdef BUCKLE_WITH_MPI

bool active() { return session().initialized && session().size > 1; }
int rank() { return session().rank; }
int size() { return session().size; }

int finalize(int exit_code) {
  Session& s = session();
  if (!s.initialized) return exit_code;
  int agreed = exit_code;
  if (s.size > 1) {
    MPI_Request r;
    MPI_Iallreduce(&exit_code, &agreed, 1, MPI_INT, MPI_MAX, s.comm, &r);
    wait_politely(&r);
  }
  MPI_Comm_free(&s.comm);
  MPI_Finalize();
  s.initialized = false;
  return agreed;
}

void announce_setup(bool ok, int64_t value) {
  if (!active() || rank() != 0) return;
  int64_t message[2] = {ok ? 1 : 0, value};
  MPI_Request r;
  MPI_Ibcast(message, 2, MPI_INT64_T, 0, communicator(), &r);
  wait_politely(&r);
}

int64_t wait_for_setup() {
  if (!active() || rank() == 0) return 0;
  int64_t message[2] = {0, 0};
  MPI_Request r;
  MPI_Ibcast(message, 2, MPI_INT64_T, 0, communicator(), &r);
  wait_politely(&r);
  if (!message[0]) throw PeerFailed();
  return message[1];
}

// ---- mpi_messages.h ----------------------------------------------------------------------

MPI_Comm communicator() { return session().comm; }

void Backoff::wait() {
  std::this_thread::sleep_for(std::chrono::microseconds(wait_us_));
  wait_us_ = wait_us_ >= 1000 ? 1000 : wait_us_ * 2;
}

void wait_politely(MPI_Request* request) {
  Backoff backoff;
  for (;;) {
    int done = 0;
    MPI_Test(request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    backoff.wait();
  }
}

Outbox::~Outbox() { wait_all(); }

void Outbox::send(int destination, int tag, Bytes data) {
  pending_.push_back(Pending{std::move(data), MPI_REQUEST_NULL});
  Pending& p = pending_.back();
  MPI_Isend(p.data.data(), static_cast<int>(p.data.size()), MPI_BYTE, destination, tag, communicator(), &p.request);
}

bool Outbox::progress() {
  bool any = false;
  for (auto it = pending_.begin(); it != pending_.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    if (done) {
      it = pending_.erase(it);
      any = true;
    } else {
      ++it;
    }
  }
  return any;
}

void Outbox::wait_all() {
  Backoff backoff;
  while (!pending_.empty()) {
    if (progress()) backoff.reset();
    else backoff.wait();
  }
}

std::optional<Message> poll(int source) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, communicator(), &flag, &status);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m;
  m.source = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.data.resize(static_cast<size_t>(count));
  MPI_Recv(m.data.data(), count, MPI_BYTE, m.source, m.tag, communicator(), MPI_STATUS_IGNORE);
  return m;
}

#else  // one process

bool active() { return false; }
int rank() { return 0; }
int size() { return 1; }
int finalize(int exit_code) { return exit_code; }
void announce_setup(bool, int64_t) {}
int64_t wait_for_setup() { return 0; }

#endif

}  // namespace buckle::parallel
