// A writer killed with SIGKILL at an arbitrary moment leaves a readable, schema-valid file in
// which every completed row and every used trace slot is whole, and which resume can finish.
// The child writes rows in a loop (flush every 7 rows, with a trace and a summary), starting
// over with new values when it reaches the end (so later kills also hit rewrites of committed
// rows); the parent kills it after a pseudo-random delay (fixed seed: the moments differ per
// trial, not per run of the test, up to scheduling), counted from the writer's start in even
// trials and from its first flush in odd ones (so that some kills hit a file with committed
// rows however slow the machine is). Set BUCKLE_CRASH_TRIALS for a longer stress run.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "engine/io/check_results.h"
#include "engine/io/results_file.h"
#include "engine/io/summary.h"
#include "tests/io/results_fixtures.h"

namespace buckle::io::test {
namespace {

constexpr int64_t kRows = 150;  // one pass takes ~20-40 ms: the kills hit first passes and rewrites
constexpr int64_t kPass = 100000;  // value of row k in pass P: P * kPass + k

[[noreturn]] void run_writer(const std::string& path, int ready_fd) {
  try {
    ResultsFile f = ResultsFile::open_existing(path, true);
    const char c = 1;
    if (write(ready_fd, &c, 1) != 1) _exit(1);
    std::vector<SampleRow> recent;
    for (int64_t pass = 0;; ++pass) {
      for (int64_t k = 0; k < kRows; ++k) {
        const SampleRow row = row_from(k, pass * kPass + k);
        f.write_row(k, row);
        recent.push_back(row);
        if (k % 7 == 6) {
          const int slot = static_cast<int>(k % f.layout().n_trace_slots);
          f.write_trace(slot, trace_from(k, pass * kPass + k, 1 + static_cast<std::size_t>(k % 11)));
          f.write_summary(summarize(recent, 3, f.layout().quantile_levels));
          f.flush();
          if (pass == 0 && k == 6 && write(ready_fd, &c, 1) != 1) _exit(1);  // the first flush is done
        }
      }
    }
  } catch (...) {
    _exit(2);
  }
}

struct TrialResult {
  int64_t completed = 0;
  int64_t traces = 0;
};

TrialResult kill_and_check(const std::string& path, int delay_us, bool after_first_flush) {
  TrialResult result;
  ResultsFile::create(path, test_layout(kRows), shard_root(kRows), test_nominal(), true).close();
  int ready[2];
  if (pipe(ready) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) run_writer(path, ready[1]);
  char c = 0;
  EXPECT_EQ(read(ready[0], &c, 1), 1);
  if (after_first_flush) {
    EXPECT_EQ(read(ready[0], &c, 1), 1);
  }
  usleep(static_cast<useconds_t>(delay_us));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  close(ready[0]);
  close(ready[1]);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the writer ended before the kill: " << status;

  const CheckReport report = check_results_file(path);
  EXPECT_TRUE(report.ok()) << ::testing::PrintToString(report.problems);
  {
    const ResultsFile f = ResultsFile::open_existing(path, false);
    const std::vector<uint8_t> done = f.completed();
    for (int64_t k = 0; k < kRows; ++k) {
      if (!done[static_cast<std::size_t>(k)]) continue;
      ++result.completed;
      const SampleRow r = f.read_row(k);
      EXPECT_EQ(row_inconsistency(r), "") << "torn completed row " << k;
      EXPECT_EQ(r.index, k);
      EXPECT_EQ(static_cast<int64_t>(r.parameters[0] - 0.5) % kPass, k);
    }
    for (int slot = 0; slot < f.layout().n_trace_slots; ++slot) {
      const TraceData t = f.read_trace(slot);
      if (t.sample_index < 0) continue;
      ++result.traces;
      EXPECT_FALSE(t.t_s.empty());
      if (t.t_s.empty()) continue;
      const auto v = static_cast<int64_t>(t.t_s[0]);
      expect_same_trace(t, trace_from(t.sample_index, v, t.t_s.size()));
    }
  }
  // Resume finishes the file.
  {
    ResultsFile f = ResultsFile::open_existing(path, true);
    const std::vector<uint8_t> done = f.completed();
    for (int64_t k = 0; k < kRows; ++k)
      if (!done[static_cast<std::size_t>(k)]) f.write_row(k, row_from(k, k));
    f.close();
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  EXPECT_EQ(f.completed(), std::vector<uint8_t>(kRows, 1));
  EXPECT_TRUE(check_results_file(path).ok());
  return result;
}

TEST(CrashSafety, WriterKilledAtRandomMomentsLeavesAValidFile) {
  TempDir dir;
  std::mt19937 rng(20250531);
  std::uniform_int_distribution<int> delay_us(500, 60000);
  int64_t completed = 0, traces = 0;
  // BUCKLE_CRASH_TRIALS=N runs more trials (a manual stress run); the suite uses 6.
  const char* env = std::getenv("BUCKLE_CRASH_TRIALS");
  const int trials = env ? std::atoi(env) : 6;
  for (int trial = 0; trial < trials; ++trial) {
    const int d = delay_us(rng);
    const bool after_flush = trial % 2 == 1;
    SCOPED_TRACE("trial " + std::to_string(trial) + ", kill " + std::to_string(d) + " us after the " +
                 (after_flush ? "first flush" : "start"));
    const TrialResult r = kill_and_check(dir.file("killed.h5"), d, after_flush);
    std::printf("  trial %d: killed %6d us after the %s: %3lld of %lld rows completed, %lld traces\n", trial, d,
                after_flush ? "first flush" : "start",
                static_cast<long long>(r.completed), static_cast<long long>(kRows), static_cast<long long>(r.traces));
    completed += r.completed;
    traces += r.traces;
  }
  // The kills were not all before the first flush (otherwise the test checks nothing).
  EXPECT_GT(completed, 0);
  EXPECT_GT(traces, 0);
}

}  // namespace
}  // namespace buckle::io::test
