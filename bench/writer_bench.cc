// Throughput of the batch runner's single HDF5 writer (engine/io/results_file.h), for the
// "how many ranks before the writer is the limit" estimate in the README (Running a study on a
// cluster). What the writer thread does per finished sample: write_row; per flush (every
// 64 rows or 10 s): flush (H5Fflush, commit flags, H5Fflush) and, when summary_due() says so,
// write_summary(summarize(the committed rows, read back from the file)) and flush again. The layout is stiffness_tolerance_mc.toml's: 14 parameters, 100,000 rows.
//   build/bin/writer_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "bench/bench_main.h"
#include "bench/synthetic_results.h"
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/results_file.h"
#include "engine/io/summary.h"

namespace {

using namespace buckle::io;

constexpr int64_t kRows = 100'000;
constexpr int kParameters = buckle::bench::kSyntheticParameters;

std::string temp_path() {
  return (std::filesystem::temp_directory_path() / ("buckle_writer_bench_" + std::to_string(::getpid()) + ".h5"))
      .string();
}

ResultsFile make_file(const std::string& path) {
  return buckle::bench::create_synthetic_file(path, kRows, "writer_bench", "ramp");
}

SampleRow row(int64_t i) {
  SampleRow r;
  r.index = i;
  r.seed = static_cast<uint64_t>(i) * 2654435761u;
  for (int j = 0; j < kParameters; ++j) r.parameters.push_back(1.0 + 1e-3 * std::sin(double(i * 31 + j)));
  r.status = "ok";
  r.F_max_N = 3700 + 100 * std::sin(double(i));
  r.F_max_over_F_cr = r.F_max_N / 3206.2;
  r.F_cr_N = 3206.2;
  r.F_cr_reduced_N = 3291.5;
  r.ramp_outcome = "deflection_limit_reached";
  r.wall_time_s = 0.1;
  return r;
}

// write_row + flush every range(0) rows (no summary): the raw row rate.
void BM_WriteRows(benchmark::State& state) {
  const std::string path = temp_path();
  {
    ResultsFile f = make_file(path);
    const int every = static_cast<int>(state.range(0));
    int64_t i = 0;
    const std::vector<SampleRow> rows = [] {
      std::vector<SampleRow> v;
      for (int64_t k = 0; k < 4096; ++k) v.push_back(row(k));
      return v;
    }();
    for (auto _ : state) {
      const int64_t p = i % kRows;
      SampleRow r = rows[static_cast<size_t>(i % 4096)];
      r.index = p;
      f.write_row(p, r);
      if (++i % every == 0) f.flush();
    }
    state.SetItemsProcessed(state.iterations());
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteRows)->Arg(1)->Arg(64)->Arg(1024)->Unit(benchmark::kMicrosecond);

// The summary of range(0) committed rows as the writer computes it: read back from the file in
// blocks, sorted in memory, written, flushed.
void BM_SummaryAndFlush(benchmark::State& state) {
  const std::string path = temp_path();
  {
    ResultsFile f = make_file(path);
    const int64_t done = state.range(0);
    for (int64_t k = 0; k < done; ++k) f.write_row(k, row(k));
    f.flush();
    for (auto _ : state) {
      f.write_summary(summarize(CommittedRows(f), f.layout().quantile_levels));
      f.flush();
    }
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_SummaryAndFlush)->Arg(1000)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMillisecond);

}  // namespace

BUCKLE_BENCHMARK_MAIN()
