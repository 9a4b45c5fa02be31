#pragma once
// BENCHMARK_MAIN with the process set-up of the `buckle` CLI (engine/cli/main.cc): the heap
// policy of engine/parallel/heap_policy.h, so that benchmarks time what the CLI runs.

#include <benchmark/benchmark.h>

#include "engine/parallel/heap_policy.h"

#define BUCKLE_BENCHMARK_MAIN()                         \
  int main(int argc, char** argv) {                     \
    buckle::parallel::keep_freed_heap_for_reuse();      \
    benchmark::Initialize(&argc, argv);                 \
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1; \
    benchmark::RunSpecifiedBenchmarks();                \
    benchmark::Shutdown();                              \
    return 0;                                           \
  }
