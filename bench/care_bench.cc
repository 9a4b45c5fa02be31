// CARE solver cost (engine/numerics/care.h) on the 12-state integral-LQR design model: one solve,
// and a 701-load gain schedule (0 .. 3500 N in 5 N steps) as the engine runs it per design.
// Goal: 701 CAREs of size 12 in under 100 ms on one core.
//   build/bin/care_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// The model is the paper-like one of tests/numerics/paper_like_care.h (also used by
// care_test.cc and tests/control/octave/care_reference.m).

#include <benchmark/benchmark.h>

#include "bench/bench_main.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/numerics/care.h"
#include "tests/numerics/paper_like_care.h"

namespace {

using Eigen::MatrixXd;

using System = buckle::control::test_support::CareProblem;

System paper_like(double F_N) { return buckle::control::test_support::paper_like_care(F_N); }

// One 12 x 12 CARE (paper-like model at 2000 N; the Newton refinement step runs, as it does
// for every load of this model).
void BM_Care12(benchmark::State& state) {
  const System s = paper_like(2000.0);
  for (auto _ : state) {
    buckle::control::CareResult r = buckle::control::solve_care(s.A, s.B, s.Q, s.R);
    if (r.status != buckle::control::CareStatus::ok) throw std::runtime_error(r.message);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Care12)->Unit(benchmark::kMicrosecond);

// The same without the Newton step (what the Schur method alone costs).
void BM_Care12NoNewton(benchmark::State& state) {
  const System s = paper_like(2000.0);
  buckle::control::CareOptions options;
  options.refine_above = INFINITY;
  for (auto _ : state) {
    buckle::control::CareResult r = buckle::control::solve_care(s.A, s.B, s.Q, s.R, options);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Care12NoNewton)->Unit(benchmark::kMicrosecond);

// A generic well-conditioned 12 x 4 system (no Newton step needed).
void BM_Care12Generic(benchmark::State& state) {
  Eigen::MatrixXd A = MatrixXd::Random(12, 12), B = MatrixXd::Random(12, 4);
  const MatrixXd Q = MatrixXd::Identity(12, 12), R = MatrixXd::Identity(4, 4);
  for (auto _ : state) {
    buckle::control::CareResult r = buckle::control::solve_care(A, B, Q, R);
    if (r.status != buckle::control::CareStatus::ok) throw std::runtime_error(r.message);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Care12Generic)->Unit(benchmark::kMicrosecond);

// 701 loads, 0 .. 3500 N in 5 N steps (model assembly outside the timed loop).
void BM_Care12Schedule701(benchmark::State& state) {
  std::vector<System> systems;
  for (int k = 0; k <= 700; ++k) systems.push_back(paper_like(5.0 * k));
  for (auto _ : state) {
    for (const System& s : systems) {
      buckle::control::CareResult r = buckle::control::solve_care(s.A, s.B, s.Q, s.R);
      if (r.status != buckle::control::CareStatus::ok) throw std::runtime_error(r.message);
      benchmark::DoNotOptimize(r.K.data());
    }
  }
}
BENCHMARK(BM_Care12Schedule701)->Unit(benchmark::kMillisecond);

}  // namespace

BUCKLE_BENCHMARK_MAIN()
