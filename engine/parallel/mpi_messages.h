#pragma once
// Point-to-point messages and polite waiting for buckle's MPI protocols (MPI build only).
//
// Every message is a byte string (MPI_BYTE) on buckle's own communicator (a duplicate of
// MPI_COMM_WORLD, so nothing else can match buckle's tags). Sends are non-blocking (Outbox keeps
// each buffer until its send completed), so two ranks that send each other large messages at
// the same time cannot deadlock; receives are probe-then-receive of whatever arrived.
// All of it from the thread that initialised MPI (mpi_session.h: MPI_THREAD_FUNNELED).

#ifdef BUCKLE_WITH_MPI

#include <mpi.h>

#include <list>
#include <optional>

#include "engine/parallel/byte_buffer.h"

namespace buckle::parallel {

MPI_Comm communicator();

// Sleeps between polls: 20 us after activity, doubling to 1 ms while nothing happens. A rank
// that waits this way costs well under 1 % of a core.
class Backoff {
 public:
  void reset() { wait_us_ = 20; }
  void wait();

 private:
  int wait_us_ = 20;
};

// Completes a non-blocking request by MPI_Test + Backoff (instead of MPI_Wait, which spins).
void wait_politely(MPI_Request* request);

class Outbox {
 public:
  Outbox() = default;
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;
  ~Outbox();  // waits for the sends still in flight
  void send(int destination, int tag, Bytes data);
  bool progress();  // tests the sends in flight, drops the completed ones; true if any completed
  void wait_all();
  bool empty() const { return pending_.empty(); }

 private:
  struct Pending {
    Bytes data;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Pending> pending_;  // list: buffers never move while MPI uses them
};

struct Message {
  int source = -1;
  int tag = -1;
  Bytes data;
};

// The next message that has arrived (from `source`, any by default), or nothing.
std::optional<Message> poll(int source = MPI_ANY_SOURCE);

}  // namespace buckle::parallel

#endif  // BUCKLE_WITH_MPI
