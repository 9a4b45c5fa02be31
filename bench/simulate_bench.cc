// Benchmarks of engine/simulate on the paper model N = 35, controller defaults, 10 kHz, load
// segments of 5 N, both planes:
//   BM_PassiveRamp           the paper case (F_imp = 2 N at 234 deg), passive, 0 -> 4000 N at
//                            1000 N/s (stops at 0.5 mm, ~2860 N); ramp loop only
//   BM_TruthPlantBuild/0     truth plant incl. the exact-ZOH family on [0, 4000] N (lift 10, for
//                            the ramp); /1: the frozen-load plant (lift 1, for buckle stability
//                            and eigen-only studies; evaluation/evaluate.h TruthUse)
//   BM_GainScheduleDesign    the 8-point gain schedule on the design model (model build excluded)
//   BM_ControlledRampLoop    the controlled ramp 0 -> 4000 N at 1000 N/s (fails at ~4003 N; runs
//                            to the first exceedance), truth and schedule prebuilt
//   BM_ControlledRampWhole   all three above together, as `buckle simulate` does per design
//   BM_StabilityBoundary/1   F_max_eigen (scan 500 N + narrowing to 0.5 N), truth and schedule
//                            prebuilt; /2: the scan's spectra two at a time on two threads
//                            (wall time; run_benchmarks.sh pins to one core, so run this one
//                            unpinned to see the two-core time)
// Goals (one core): whole controlled ramp under 100 ms, F_max_eigen under 50 ms.
// Run through bench/run_benchmarks.sh (repetitions, medians, machine notes).

#include <benchmark/benchmark.h>

#include "bench/bench_main.h"

#include <memory>

#include "engine/model/structural_model.h"
#include "engine/simulate/stability.h"
#include "engine/evaluation/evaluate.h"

namespace {

using namespace buckle;

// benchmark 1.7.1 (Debian) has DoNotOptimize(T&) with a "+r,m" constraint that GCC 12 at -O3
// miscompiles for doubles (the value read back is garbage; fixed upstream in 1.8). Only the
// const& overload is used here.
void keep(const double& x) { benchmark::DoNotOptimize(x); }

study::EvaluationInput input() {
  study::EvaluationInput in;  // paper model and controller defaults
  in.load.start_N = 0;
  in.load.end_N = 4000;
  in.load.ramp_rate_N_per_s = 1000;
  return in;
}

// The design model once (the schedule benchmark times only the design itself).
std::shared_ptr<const model::StructuralModel> design_model() {
  static const auto m = std::make_shared<const model::StructuralModel>(model::build_structural_model(input().design));
  return m;
}

void BM_PassiveRamp(benchmark::State& state) {
  const study::EvaluationInput in = input();
  const simulate::TruthPlant truth = study::build_truth(in);
  const simulate::RampSetup setup = study::ramp_setup(in);
  simulate::RampResult r;
  for (auto _ : state) {
    r = simulate::simulate_ramp(truth, nullptr, setup);
    keep(r.F_max_N);
  }
  state.counters["F_N"] = r.F_max_N;
  state.counters["samples"] = static_cast<double>(r.steps);
}

void BM_TruthPlantBuild(benchmark::State& state) {
  const study::EvaluationInput in = input();
  const study::TruthUse use = state.range(0) == 0 ? study::TruthUse::ramp : study::TruthUse::frozen_load;
  int nodes = 0;
  for (auto _ : state) {
    const simulate::TruthPlant truth = study::build_truth(in, use);
    nodes = truth.families[0]->nodes();
    benchmark::DoNotOptimize(truth.families[0].get());
  }
  state.counters["family_nodes"] = nodes;
}

void BM_GainScheduleDesign(benchmark::State& state) {
  const study::EvaluationInput in = input();
  for (auto _ : state) {
    control::GainSchedule schedule(design_model(), in.controller);
    benchmark::DoNotOptimize(schedule.points().data());
  }
}

void BM_ControlledRampLoop(benchmark::State& state) {
  const study::EvaluationInput in = input();
  const simulate::TruthPlant truth = study::build_truth(in);
  const auto schedule = std::make_shared<control::GainSchedule>(design_model(), in.controller);
  const simulate::RampSetup setup = study::ramp_setup(in);
  simulate::RampResult r;
  for (auto _ : state) {
    // A fresh copy of the schedule per run: its gain cache fills during the ramp.
    control::SampledController controller(in.controller, std::make_shared<control::GainSchedule>(*schedule));
    r = simulate::simulate_ramp(truth, &controller, setup);
    keep(r.F_max_N);
  }
  state.counters["F_max_N"] = r.F_max_N;
  state.counters["samples"] = static_cast<double>(r.steps);
}

void BM_ControlledRampWhole(benchmark::State& state) {
  const study::EvaluationInput in = input();
  simulate::RampResult r;
  for (auto _ : state) {
    const simulate::TruthPlant truth = study::build_truth(in);
    control::SampledController controller(in.controller,
                                          std::make_shared<control::GainSchedule>(design_model(), in.controller));
    r = simulate::simulate_ramp(truth, &controller, study::ramp_setup(in));
    keep(r.F_max_N);
  }
  state.counters["F_max_N"] = r.F_max_N;
}

void BM_StabilityBoundary(benchmark::State& state) {
  const study::EvaluationInput in = input();
  const simulate::TruthPlant truth = study::build_truth(in);
  control::GainSchedule schedule(design_model(), in.controller);
  simulate::BoundaryOptions o;
  o.F_start_N = in.load.start_N;
  o.F_end_N = in.load.end_N;
  o.threads = static_cast<int>(state.range(0));
  simulate::StabilityBoundary b;
  for (auto _ : state) {
    b = simulate::stability_boundary(truth, &schedule, in.controller, o);
    keep(b.F_max_eigen_N);
  }
  state.counters["F_max_eigen_N"] = b.F_max_eigen_N;
  state.counters["evaluations"] = b.evaluations;
}

BENCHMARK(BM_PassiveRamp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TruthPlantBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GainScheduleDesign)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ControlledRampLoop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ControlledRampWhole)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StabilityBoundary)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StabilityBoundary)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BUCKLE_BENCHMARK_MAIN()
