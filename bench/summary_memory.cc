// Time and memory of /summary for a results file of many rows, without computing the samples:
// `create` writes a synthetic file with stiffness_tolerance_mc.toml's layout (14 parameters),
// every row committed; `summarize` computes the summary of its committed rows as the batch
// runner does at the end of a run (read back from the file in blocks), writes and flushes it,
// and prints the wall time. Run the second under /usr/bin/time for its peak RSS:
//   build-ci/bin/summary_memory create /tmp/s.h5 1000000 eigen
//   /usr/bin/time -v build-ci/bin/summary_memory summarize /tmp/s.h5
// Rows: uniform parameters within +-10 %, F_max_eigen_N from them on a 0.01 N grid (ties),
// 1 in 1000 rows "error"; F_max_N NaN ("eigen", as an eigen Monte Carlo) or finite too ("both").

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <string>

#include "bench/synthetic_results.h"
#include "engine/io/results_file.h"
#include "engine/io/summary.h"
#include "engine/parallel/heap_policy.h"

namespace {

using namespace buckle::io;

constexpr int kParameters = buckle::bench::kSyntheticParameters;

int create(const std::string& path, int64_t rows, bool both) {
  ResultsFile f = buckle::bench::create_synthetic_file(path, rows, "summary_memory", both ? "both" : "eigen");
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> tolerance(-0.1, 0.1);
  SampleRow r;
  r.parameters.resize(kParameters);
  for (int64_t i = 0; i < rows; ++i) {
    r.index = i;
    r.seed = static_cast<uint64_t>(i);
    double F = 3700;
    for (int j = 0; j < kParameters; ++j) {
      const double t = tolerance(rng);
      r.parameters[static_cast<std::size_t>(j)] = 1 + t;
      F += (j + 1) * 30 * t;
    }
    const bool error = i % 1000 == 999;
    r.status = error ? "error" : "ok";
    r.message = error ? "synthetic failure" : "";
    r.eigen_outcome = error ? "" : "found";
    r.F_max_eigen_N = error ? kNotEvaluated : std::round(100 * F) / 100;
    r.F_max_N = error || !both ? kNotEvaluated : std::round(2 * (F + 300 * tolerance(rng))) / 2;
    r.ramp_outcome = error || !both ? "" : "deflection_limit_reached";
    r.F_cr_N = 3206.2;
    r.F_max_over_F_cr = r.F_max_N / r.F_cr_N;  // finite where F_max is (check-results requires it)
    r.wall_time_s = 0.04;
    f.write_row(i, r);
    if (i % 4096 == 4095) f.flush();
  }
  f.close();
  return 0;
}

int summarize_file(const std::string& path) {
  ResultsFile f = ResultsFile::open_existing(path, true);
  const auto t0 = std::chrono::steady_clock::now();
  const SummaryData s = summarize(CommittedRows(f), f.layout().quantile_levels);
  f.write_summary(s);
  f.flush();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%lld completed rows, %lld F_max_eigen_N values: summary %.2f s\n", static_cast<long long>(s.n_completed),
              static_cast<long long>(s.at("F_max_eigen_N").stats.count), seconds);
  f.close();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  buckle::parallel::keep_freed_heap_for_reuse();  // the heap policy of the buckle CLI
  const std::string what = argc > 1 ? argv[1] : "";
  try {
    if (what == "create" && argc == 5) {
      char* end = nullptr;
      const long long rows = std::strtoll(argv[3], &end, 10);
      const std::string kind = argv[4];
      if (*end != '\0' || rows < 1 || (kind != "eigen" && kind != "both")) {
        std::fprintf(stderr, "summary_memory: ROWS = '%s' must be a whole number >= 1, KIND = '%s' eigen or both\n",
                     argv[3], argv[4]);
        return 2;
      }
      return create(argv[2], rows, kind == "both");
    }
    if (what == "summarize" && argc == 3) return summarize_file(argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "summary_memory: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: summary_memory create FILE ROWS eigen|both\n       summary_memory summarize FILE\n");
  return 2;
}
