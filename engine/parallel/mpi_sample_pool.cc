#include "engine/parallel/mpi_sample_pool.h"

#ifdef BUCKLE_WITH_MPI

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "engine/parallel/mpi_messages.h"
#include "engine/parallel/mpi_session.h"
#include "engine/parallel/mpi_wire.h"

namespace buckle::study::mpi {
namespace {

enum Tag : int { kRequest = 11, kWork = 12, kResult = 13, kDropped = 14, kFinish = 15, kBye = 16 };

parallel::Bytes encode_ints(const std::vector<int64_t>& v) {
  parallel::ByteWriter w;
  w.put_vector(v);
  return w.take();
}

std::vector<int64_t> decode_ints(const parallel::Bytes& b) {
  parallel::ByteReader r(b);
  std::vector<int64_t> v = r.get_vector<int64_t>();
  if (!r.at_end()) throw std::runtime_error("MPI message with trailing bytes");
  return v;
}

}  // namespace

SampleCoordinator::SampleCoordinator(int threads, Evaluate evaluate)
    : threads_(std::max(1, threads)), evaluate_(std::move(evaluate)),
      parked_(static_cast<size_t>(parallel::size()), 0) {}

SampleCoordinator::~SampleCoordinator() { finish(); }

long long SampleCoordinator::run(const std::vector<WorkItem>& items, const Deliver& deliver,
                                 const ShouldStop& should_stop) {
  return run(
      static_cast<int64_t>(items.size()), [&items](int64_t j) { return items[static_cast<size_t>(j)]; }, deliver,
      should_stop);
}

long long SampleCoordinator::run(int64_t count, const std::function<WorkItem(int64_t)>& item, const Deliver& deliver,
                                 const ShouldStop& should_stop) {
  const int ranks = parallel::size();
  std::mutex mutex;  // guards next: items next .. count - 1 are still to be handed out
  int64_t next = 0;
  std::unordered_map<int64_t, WorkItem> remote;  // handed to a worker, by plan index (main thread only)
  long long dropped = 0;
  std::atomic<bool> local_done{false};

  // Rank 0's own share: one sample at a time from the front, like the workers' batches.
  std::thread local([&] {
#pragma omp parallel num_threads(threads_)
    {
      for (;;) {
        WorkItem w;
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (next == count || should_stop()) break;
          w = item(next++);
        }
        deliver(w, evaluate_(w.index, w.keep_traces));
      }
    }
    local_done = true;
  });

  parallel::Outbox outbox;
  parallel::Backoff backoff;
  for (;;) {
    bool busy = outbox.progress();
    while (std::optional<parallel::Message> m = parallel::poll()) {
      busy = true;
      switch (m->tag) {
        case kRequest: {
          const std::vector<int64_t> wanted = decode_ints(m->data);
          parked_.at(static_cast<size_t>(m->source)) = wanted.empty() ? 1 : std::max<int64_t>(1, wanted[0]);
          break;
        }
        case kResult: {
          SampleOutcome outcome = decode_outcome(m->data);
          const auto it = remote.find(outcome.index);
          if (it == remote.end())
            throw std::logic_error("rank " + std::to_string(m->source) + " returned sample " +
                                   std::to_string(outcome.index) + ", which it was not given");
          const WorkItem w = it->second;
          remote.erase(it);
          deliver(w, std::move(outcome));
          break;
        }
        case kDropped:
          for (int64_t index : decode_ints(m->data)) dropped += static_cast<long long>(remote.erase(index));
          break;
        default:
          throw std::logic_error("unexpected MPI message (tag " + std::to_string(m->tag) + ") from rank " +
                                 std::to_string(m->source));
      }
    }
    const bool stopping = should_stop();
    for (int r = 1; r < ranks; ++r) {
      long long& wanted = parked_[static_cast<size_t>(r)];
      if (wanted == 0 || stopping) continue;
      std::vector<int64_t> batch;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next == count) break;
        const long long share = std::max<long long>(1, (count - next) / ranks);
        const long long n = std::min<long long>(wanted, share);
        for (long long k = 0; k < n; ++k) {
          const WorkItem w = item(next++);
          batch.push_back(w.index);
          batch.push_back(w.keep_traces ? 1 : 0);
          remote[w.index] = w;
        }
      }
      outbox.send(r, kWork, encode_ints(batch));
      wanted = 0;
      busy = true;
    }
    if (local_done && remote.empty()) break;  // the local team stops only when todo is empty or on stop
    if (busy) backoff.reset();
    else backoff.wait();
  }
  local.join();
  outbox.wait_all();
  std::lock_guard<std::mutex> lock(mutex);
  return dropped + (count - next);
}

void SampleCoordinator::finish() {
  if (finished_) return;
  finished_ = true;
  const int ranks = parallel::size();
  parallel::Outbox outbox;
  for (int r = 1; r < ranks; ++r) outbox.send(r, kFinish, {});
  int byes = 0;
  parallel::Backoff backoff;
  while (byes < ranks - 1) {
    bool busy = outbox.progress();
    // Requests still in flight (and, after an error, results nobody waits for) are received
    // and dropped; each worker's BYE is its last message.
    while (std::optional<parallel::Message> m = parallel::poll()) {
      busy = true;
      if (m->tag == kBye) ++byes;
    }
    if (busy) backoff.reset();
    else backoff.wait();
  }
  outbox.wait_all();
}

void serve_samples(int threads, const Evaluate& evaluate, const ShouldStop& should_stop) {
  threads = std::max(1, threads);
  std::mutex mutex;
  std::condition_variable work_ready;
  std::deque<std::pair<int64_t, bool>> queue;  // received, not started
  std::deque<parallel::Bytes> done;            // encoded outcomes to send
  bool finishing = false;

  std::thread compute([&] {
#pragma omp parallel num_threads(threads)
    {
      for (;;) {
        std::pair<int64_t, bool> w;
        {
          std::unique_lock<std::mutex> lock(mutex);
          work_ready.wait(lock, [&] { return !queue.empty() || finishing; });
          if (queue.empty()) break;
          w = queue.front();
          queue.pop_front();
        }
        parallel::Bytes b = encode_outcome(evaluate(w.first, w.second));
        std::lock_guard<std::mutex> lock(mutex);
        if (!finishing) done.push_back(std::move(b));
      }
    }
  });

  parallel::Outbox outbox;
  parallel::Backoff backoff;
  bool requested = false;
  bool finish = false;
  while (!finish) {
    bool busy = outbox.progress();
    std::deque<parallel::Bytes> ready;
    size_t queued = 0;
    std::vector<int64_t> drop;
    const bool interrupted = should_stop();
    {
      std::lock_guard<std::mutex> lock(mutex);
      ready.swap(done);
      if (interrupted) {
        for (const auto& q : queue) drop.push_back(q.first);
        queue.clear();
      }
      queued = queue.size();
    }
    for (parallel::Bytes& b : ready) {
      outbox.send(0, kResult, std::move(b));
      busy = true;
    }
    if (!drop.empty()) {
      outbox.send(0, kDropped, encode_ints(drop));
      busy = true;
    }
    if (!interrupted && !requested && queued < static_cast<size_t>(threads)) {
      outbox.send(0, kRequest, encode_ints({threads}));
      requested = true;
      busy = true;
    }
    while (std::optional<parallel::Message> m = parallel::poll(0)) {
      busy = true;
      if (m->tag == kWork) {
        const std::vector<int64_t> batch = decode_ints(m->data);
        {
          std::lock_guard<std::mutex> lock(mutex);
          for (size_t k = 0; k + 1 < batch.size(); k += 2) queue.emplace_back(batch[k], batch[k + 1] != 0);
        }
        work_ready.notify_all();
        requested = false;
      } else if (m->tag == kFinish) {
        finish = true;
        break;
      } else {
        throw std::logic_error("unexpected MPI message (tag " + std::to_string(m->tag) + ") from rank 0");
      }
    }
    if (busy) backoff.reset();
    else if (!finish) backoff.wait();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    queue.clear();
    finishing = true;
  }
  work_ready.notify_all();
  compute.join();
  outbox.send(0, kBye, {});
  outbox.wait_all();
}

}  // namespace buckle::study::mpi

#endif  // BUCKLE_WITH_MPI
