// Benchmarks of the FE model: assembly alone, F_cr alone (both planes, sparse
// shift-invert Lanczos) and both together, for the paper's N = 35 and a fine N = 2001.
// Goals (one core): N = 35 under 5 ms, N = 2001 under 1 s, assembly + F_cr.
// Run through bench/run_benchmarks.sh (repetitions, medians, machine notes).

#include <benchmark/benchmark.h>

#include "bench/bench_main.h"

#include "engine/model/beam_column_parameters.h"
#include "engine/model/buckling.h"
#include "engine/model/fe_model.h"

namespace {

buckle::model::BeamColumnParameters parameters(benchmark::State& state) {
  buckle::model::BeamColumnParameters p;
  p.nodes = static_cast<int>(state.range(0));
  return p;
}

void BM_Assemble(benchmark::State& state) {
  const auto p = parameters(state);
  for (auto _ : state) {
    buckle::model::FeModel m = buckle::model::assemble_fe_model(p);
    benchmark::DoNotOptimize(m.K_e.valuePtr());
    benchmark::ClobberMemory();
  }
  state.counters["dofs"] = 4.0 * p.nodes;
}

void BM_CriticalLoad(benchmark::State& state) {
  const buckle::model::FeModel m = buckle::model::assemble_fe_model(parameters(state));
  double F = 0;
  for (auto _ : state) {
    F = buckle::model::critical_load_N(m);
    benchmark::DoNotOptimize(F);
  }
  state.counters["F_cr_N"] = F;
}

void BM_AssembleAndCriticalLoad(benchmark::State& state) {
  const auto p = parameters(state);
  double F = 0;
  for (auto _ : state) {
    F = buckle::model::critical_load_N(buckle::model::assemble_fe_model(p));
    benchmark::DoNotOptimize(F);
  }
  state.counters["F_cr_N"] = F;
}

BENCHMARK(BM_Assemble)->Arg(35)->Arg(2001)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CriticalLoad)->Arg(35)->Arg(2001)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AssembleAndCriticalLoad)->Arg(35)->Arg(2001)->Unit(benchmark::kMillisecond);

}  // namespace

BUCKLE_BENCHMARK_MAIN()
